"""Which arm parts may touch the tube: the two objectives of the original project."""

from __future__ import annotations

from pixelreach.sim import Robot

OBJECTIVES = ("arm", "gripper")


def win_links(objective: str, robot: type[Robot]) -> tuple[str, ...]:
    """Objective 1, arm: any of the robot's links; objective 2, gripper: its end effector only
    (the original's COLLISION_POINT)."""
    return robot.links if objective == "arm" else (robot.end_effector,)


def classify(touched: frozenset[str], win_links: frozenset[str]) -> str | None:
    """'win' when only allowed parts touch the tube, 'wrong_contact' when any other does."""
    if not touched:
        return None
    return "win" if touched <= win_links else "wrong_contact"
