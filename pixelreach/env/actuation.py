"""How an action moves the arm through one agent step (step_seconds), one class per control mode.

Each actuator also carries the sim gap's actuation error: a gain and a bias on every commanded
increment, and a latency queue that makes actions act some steps late. A control mode is an
Actuator subclass decorated with ``@CONTROLS.register("<name>")``, in any file.
"""

from __future__ import annotations

from collections import deque
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from pixelreach.env.config import EnvConfig
from pixelreach.env.registry import CONTROLS
from pixelreach.env.simgap import NOMINAL, SimGap
from pixelreach.sim import (
    Touch,
    World,
    joint_torques,
    position_targets,
    velocity_targets,
)


class Actuator:
    """The common part: the sim gap's error and latency around a mode's ``drive``."""

    actions: ClassVar[str] = "discrete"  # or "continuous": which agents can drive it
    dynamic: ClassVar[bool] = False  # pybullet's dynamics carry the joints on between steps

    @classmethod
    def sim_timestep(cls, cfg: EnvConfig) -> float | None:
        """The physics step (s) this mode needs, or None for pybullet's default."""
        return None

    def __init__(
        self, world: World, cfg: EnvConfig, stop_links: frozenset[str], stop_on_ground: bool
    ):
        self.world, self.arm, self.cfg = world, world.arm, cfg
        self.stop_links = stop_links  # contacts that end a move
        self.stop_on_ground = stop_on_ground  # and whether a ground contact does
        self.n_joints = len(self.arm.joints)
        self.gap = NOMINAL
        self._pending: deque = deque()  # actions still in flight (latency)
        self.effort = 0.0  # ||a||^2 of the agent's last action, in action fractions
        self.reset()

    def set_gap(self, gap: SimGap) -> None:
        self.gap = gap
        self._pending = deque([None] * gap.latency)

    def reset(self) -> None:
        self._pending = deque([None] * self.gap.latency)

    def step(self, action) -> Touch:
        """Apply ``action`` (or, with latency, the one it displaces); returns what it ran into."""
        action = self.parse(action)
        self.effort = self.effort_of(action)  # the agent's choice pays, even while in flight
        if self._pending:
            self._pending.append(action)
            action = self._pending.popleft()
        return self.drive(action, self.gap.gain, self.gap.offset)

    def parse(self, action):
        raise NotImplementedError

    def effort_of(self, action) -> float:
        """||a||^2 of a parsed action, in fractions of the mode's full command."""
        raise NotImplementedError

    def drive(self, action, gain: float, bias: float) -> Touch:
        raise NotImplementedError

    def get_state(self) -> dict[str, Any]:
        pending = [None if a is None else np.asarray(a).tolist() for a in self._pending]
        return {"pending": pending}

    def set_state(self, state: dict[str, Any]) -> None:
        self._pending = deque(state["pending"])


class _Kinematic(Actuator):
    """The original's teleport-and-hold: joints jump to their targets, swept in substeps so a
    move stops at its first contact. Velocities are the step's mean motion."""

    def __init__(
        self, world: World, cfg: EnvConfig, stop_links: frozenset[str], stop_on_ground: bool
    ):
        super().__init__(world, cfg, stop_links, stop_on_ground)
        self.action_space = gym.spaces.Discrete(2 * self.n_joints)

    def parse(self, action) -> int:
        return int(action)

    def effort_of(self, action) -> float:
        return 1.0  # one joint, one full increment

    def drive(self, action, gain: float, bias: float) -> Touch:
        before = self.arm.angles
        targets = self.targets(action, gain, bias)
        touch = self.world.move(targets, self.cfg.substeps, self.stop_links, self.stop_on_ground)
        if self.cfg.obs == "state":  # only a state observation shows them; pixels skip the cost
            self.arm.velocities = (self.arm.angles - before) / self.cfg.step_seconds
        return touch

    def targets(self, action, gain: float, bias: float) -> np.ndarray:
        raise NotImplementedError


@CONTROLS.register("position")
class PositionControl(_Kinematic):
    """Each action nudges one joint's absolute target by ±joint_delta rad (clamped)."""

    def reset(self) -> None:
        super().reset()
        self._targets = self.arm.angles.copy()

    def targets(self, action, gain: float, bias: float) -> np.ndarray:
        arm = self.arm
        self._targets = position_targets(
            self._targets, action, arm.lower, arm.upper, self.cfg.joint_delta, gain, bias
        )
        return self._targets

    def get_state(self) -> dict[str, Any]:
        return super().get_state() | {"targets": self._targets.tolist()}

    def set_state(self, state: dict[str, Any]) -> None:
        super().set_state(state)
        self._targets = np.array(state["targets"], dtype=np.float64)


@CONTROLS.register("velocity")
class VelocityControl(_Kinematic):
    """Each action nudges one joint's velocity by ±velocity_delta rad/step (clamped to
    ±velocity_max); every joint then moves by its velocity and stops at a limit."""

    def reset(self) -> None:
        super().reset()
        self._velocity = np.zeros(self.n_joints)

    def targets(self, action, gain: float, bias: float) -> np.ndarray:
        arm, c = self.arm, self.cfg
        targets, self._velocity = velocity_targets(
            arm.angles, self._velocity, action, arm.lower, arm.upper,
            c.velocity_delta, c.velocity_max, gain, bias,
        )  # fmt: skip
        return targets

    def get_state(self) -> dict[str, Any]:
        return super().get_state() | {"velocity": self._velocity.tolist()}

    def set_state(self, state: dict[str, Any]) -> None:
        super().set_state(state)
        self._velocity = np.array(state["velocity"], dtype=np.float64)


@CONTROLS.register("torque")
class TorqueControl(Actuator):
    """The lesson's: a Box in [-1, 1] per joint, the torque as a fraction of max_torque N·m,
    integrated by pybullet's dynamics (motors off, optional gravity compensation). The joint
    limits are pybullet's soft constraint, or hard end stops with hard_joint_limits."""

    actions = "continuous"
    dynamic = True

    @classmethod
    def sim_timestep(cls, cfg: EnvConfig) -> float | None:
        return cfg.step_seconds / cfg.torque_substeps

    def __init__(
        self, world: World, cfg: EnvConfig, stop_links: frozenset[str], stop_on_ground: bool
    ):
        world.torque_mode()
        super().__init__(world, cfg, stop_links, stop_on_ground)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.n_joints,), np.float32)

    def set_gap(self, gap: SimGap) -> None:
        super().set_gap(gap)
        self.arm.scale_mass(gap.mass_scale)
        self.arm.torque_mode(gap.friction)

    def parse(self, action) -> np.ndarray:
        return np.array(action, dtype=np.float64)

    def effort_of(self, action) -> float:
        fraction = np.clip(action, -1.0, 1.0)  # what joint_torques applies
        return float(fraction @ fraction)

    def drive(self, action, gain: float, bias: float) -> Touch:
        c = self.cfg
        torques = joint_torques(action, c.max_torque, self.n_joints, gain, bias)
        return self.world.drive(
            torques,
            c.torque_substeps,
            self.stop_links,
            self.stop_on_ground,
            c.gravity_compensation,
            c.hard_joint_limits,
        )
