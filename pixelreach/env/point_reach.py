"""The lesson's task for the torque arm: bring the tip within ``goal_tolerance`` of a goal point.

The goal is drawn per episode in the arm's x–z plane (y = 0), polar about joint1's pivot: a
radius in goal_radius_range and a tilt from the vertical in goal_angle_range (workspace.py; the
config refuses regions the arm cannot reach or that lie too near the ground). There is no tube;
a drawn, non-colliding sphere of the tolerance's radius shows the goal to a camera. The episode
ends on reach ("win", terminated, unless ``reach_ends_episode`` is off) or at max_steps
("timeout", truncated), as the course page's MDP does. The ground is only a collision: were its
contact an ending, a reward of -distance per step would pay the arm to crash into it (the
episode's remaining penalties stop). Reach is checked at the end of each agent step.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from pixelreach import checks
from pixelreach.env import placement, workspace
from pixelreach.env.placement import Span
from pixelreach.env.registry import ROBOTS, TASKS
from pixelreach.env.rewards import Reward
from pixelreach.env.task import TERMINAL, Task
from pixelreach.sim import Touch, World

if TYPE_CHECKING:
    from pixelreach.env.config import EnvConfig

GOAL_RGBA = (0.1, 0.85, 0.1, 1.0)  # green: unlike any arm part or the ground


@TASKS.register("point")
class PointReach(Task):
    uses_tube = False
    stop_on_ground = False

    @classmethod
    def check_config(cls, cfg: EnvConfig, p: str) -> None:
        floor = cfg.ground_z + cfg.goal_tolerance + workspace.PROBE_CLEARANCE
        reach = ROBOTS[cfg.robot].reach
        low = workspace.lowest_z(reach, cfg.goal_radius_range, cfg.goal_angle_range)
        checks.require(
            f"{p}goal_angle_range",
            list(cfg.goal_angle_range),
            low >= floor,
            f"puts goals as low as z={low:.3f} m, below ground_z + goal_tolerance + "
            f"{workspace.PROBE_CLEARANCE} m = {floor:.3f} m (lower the high end)",
        )
        if cfg.goal_marker_radius is not None:
            checks.positive(f"{p}goal_marker_radius", cfg.goal_marker_radius, 0.5)

    def __init__(self, world: World, cfg: EnvConfig):
        super().__init__(world, cfg)
        if not cfg.reach_ends_episode:
            self.terminal = TERMINAL - {"win"}
        self.spans = (
            Span("goal_radius", *cfg.goal_radius_range, radial=True),
            Span("goal_angle", *cfg.goal_angle_range),
        )
        self.reward_fn = Reward(mode=cfg.reward, gamma=cfg.gamma, max_steps=cfg.max_steps)
        radius = cfg.goal_tolerance if cfg.goal_marker_radius is None else cfg.goal_marker_radius
        self.marker = world.add_marker(radius, GOAL_RGBA)
        self.goal = np.zeros(3)
        self.polar = (0.0, 0.0)  # this episode's (radius m, tilt rad)

    def place(self, rng: np.random.Generator, options: dict[str, Any]) -> None:
        """A new goal: ``options["goal_radius"]`` / ``["goal_angle"]`` where given, else drawn."""
        drawn = placement.draw(self.spans, rng, options, self.level)
        self._set_goal(drawn["goal_radius"], drawn["goal_angle"])

    def placement_schema(self, options: dict[str, Any]) -> dict[str, Any]:
        """A goal the arm can reach above the ground, as check_config holds the goal region
        to: its radius, and its tilt at that radius (at every radius of goal_radius_range
        where the radius is drawn)."""
        reach, cfg = self.arm.robot.reach, self.cfg
        low, high = workspace.radius_reach(reach)
        given = options.get("goal_radius")
        radii = [given, given] if placement.is_number(given) else list(cfg.goal_radius_range)

        def radius(key: str, value) -> None:
            checks.finite(key, value)
            bound = f"is outside the arm's reach: must be in [{low:.3f}, {high:.3f}] m"
            checks.require(key, value, low <= value <= high, bound)

        def angle(key: str, value) -> None:
            checks.finite(key, value)
            a_low, a_high = workspace.angle_reach(reach, *radii)
            at = f"[{a_low:.3f}, {a_high:.3f}] rad at goal radii {radii}"
            checks.require(
                key, value, a_low <= value <= a_high, f"is out of reach: must be in {at}"
            )
            floor = cfg.ground_z + cfg.goal_tolerance + workspace.PROBE_CLEARANCE
            z = workspace.lowest_z(reach, radii, (value, value))
            below = f"puts the goal as low as z={z:.3f} m, under the floor of {floor:.3f} m"
            checks.require(key, value, z >= floor, below)

        return {"goal_radius": radius, "goal_angle": angle}

    def _set_goal(self, radius: float, angle: float) -> None:
        self.polar = (float(radius), float(angle))
        x, z = workspace.to_xz(self.arm.robot.reach, *self.polar)
        self.goal = np.array([x, 0.0, z])
        self.world.sim.move_body(self.marker, self.goal)

    def target(self) -> tuple[float, float, float]:
        """The goal (metres), what a state observation shows."""
        return tuple(self.goal)

    def reach_point(self) -> np.ndarray:
        """The tip (metres), where distance() measures from."""
        return self.arm.tip()

    def distance(self) -> float:
        """The tip (the probe's far end) to the goal, metres."""
        return float(np.linalg.norm(self.arm.tip() - self.goal))

    def begin(self) -> float:
        distance = self.distance()
        self.reward_fn.reset(distance)
        return distance

    def outcome(self, touch: Touch, step: int, distance: float) -> str | None:
        """win (within the tolerance) | timeout, or None while the episode goes on."""
        if distance <= self.cfg.goal_tolerance:
            return "win"
        return "timeout" if step >= self.cfg.max_steps else None

    def _reward(self, outcome: str | None, distance: float, step: int, touch) -> tuple[float, dict]:
        return self.reward_fn(outcome, distance, step, absorbing=outcome in self.terminal)

    def info(self) -> dict[str, Any]:
        goal = self.goal.tolist()
        return {"goal": goal, "target": goal}

    def get_state(self) -> dict[str, Any]:
        return {
            "polar": list(self.polar),
            "level": self.level,
            "reward": dict(vars(self.reward_fn)),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        self._set_goal(*state["polar"])
        self.level = float(state["level"])
        vars(self.reward_fn).update(state["reward"])
