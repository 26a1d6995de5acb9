"""Which arm parts may touch the tube: the two objectives of the original project."""

from __future__ import annotations

from pixelreach.sim import ARM_LINKS

OBJECTIVES = ("arm", "gripper")

# Objective 1: any arm part; objective 2: the gripper base only (COLLISION_POINT).
WIN_LINKS = {"arm": ARM_LINKS, "gripper": ("gripperbase",)}


def classify(touched: frozenset[str], win_links: frozenset[str]) -> str | None:
    """'win' when only allowed parts touch the tube, 'wrong_contact' when any other does."""
    if not touched:
        return None
    return "win" if touched <= win_links else "wrong_contact"
