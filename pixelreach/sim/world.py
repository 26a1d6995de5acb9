"""Ground, arm and tube in one client; kinematic moves that stop at the first contact."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pixelreach.sim.arm import Arm
from pixelreach.sim.client import BulletSim
from pixelreach.sim.robots import DEFAULT


@dataclass(frozen=True)
class TubeSpec:
    """The target of the original world: a fixed cylinder standing on the ground."""

    radius: float = 0.05  # metres
    length: float = 0.15  # metres
    x: float = 1.15  # centre along x, metres (y = 0 unless placed elsewhere)
    rgba: tuple[float, float, float, float] = (0.01, 0.5, 0.5, 1.0)  # the original's teal


@dataclass(frozen=True)
class Touch:
    """What a move ran into, if anything."""

    links: frozenset[str]  # arm links touching the tube
    grounded: bool  # the probe's lowest point at or below the ground threshold
    limits: int = 0  # controlled joints that were at or past a joint limit during the move

    @property
    def any(self) -> bool:
        return bool(self.links) or self.grounded


class World:
    def __init__(
        self,
        sim: BulletSim,
        dof: int = 2,
        tube: TubeSpec | None = TubeSpec(),
        ground_z: float = 0.05,
        contact_margin: float = 0.0,
        base_limit: float | None = None,
        robot: str = DEFAULT,
    ):
        """``tube=None`` builds a world without a tube (the point-reach task's); ``robot`` is a
        name in sim.robots.ROBOTS, ``base_limit`` None its URDF's."""
        self.sim = sim
        self.spec = tube
        self.ground_z = ground_z  # metres: the original's groundContact
        self.contact_margin = contact_margin  # metres: how close counts as touching
        self.ground = sim.create_plane(20.0, (0.75, 0.75, 0.72, 1.0))
        self.arm = Arm(sim, dof, base_limit, robot)
        self.tube = None
        if tube is not None:
            self.tube = sim.create_cylinder(
                tube.radius, tube.length, (tube.x, 0.0, tube.length / 2), tube.rgba
            )
            self.place_tube(tube.x)

    def place_tube(self, x: float, y: float = 0.0) -> None:
        self.tube_x, self.tube_y = float(x), float(y)
        self.sim.move_body(self.tube, (self.tube_x, self.tube_y, self.spec.length / 2))
        r, length = self.spec.radius, self.spec.length
        # read on every step: built once per placement
        self._tube_aabb = np.array([[x - r, y - r, 0.0], [x + r, y + r, length]])

    def tube_aabb(self) -> np.ndarray:
        return self._tube_aabb

    def add_marker(self, radius: float, rgba) -> int:
        """A drawn, non-colliding sphere (moved with ``sim.move_body``)."""
        return self.sim.create_marker(radius, (0.0, 0.0, -1.0), rgba)

    def touch(self) -> Touch:
        links = ()
        if self.tube is not None:
            links = self.sim.touching_links(self.tube, self.arm.body, self.contact_margin)
        grounded = bool(self.arm.middle_aabb()[0, 2] <= self.ground_z)
        return Touch(frozenset(self.arm.link_names[i] for i in links), grounded)

    def _clear_of_everything(self, reach: float) -> bool:
        """True when every arm point is more than ``reach`` metres from the tube and the probe's
        lowest point is more than ``reach`` above the ground threshold."""
        if self.arm.middle_aabb()[0, 2] - reach <= self.ground_z:
            return False
        if self.tube is None:
            return True
        return not self.sim.touching_links(self.tube, self.arm.body, reach + self.contact_margin)

    def torque_mode(self, friction: float = 0.0) -> None:
        """Ready the arm for dynamics: motors off, and the base box, which sits on the ground
        plane, no longer collides with it (a fixed contact that only costs solver time)."""
        self.arm.torque_mode(friction)
        self.sim.no_collision(
            self.ground, self.arm.body, -1, self.arm.link_index[self.arm.robot.ground_link]
        )

    def drive(
        self,
        torques,
        steps: int,
        stop_links: frozenset[str],
        stop_on_ground: bool = True,
        compensate: bool = True,
        hard_limits: bool = False,
    ) -> Touch:
        """``steps`` physics steps with ``torques`` (N·m) on the joints, plus the nominal arm's
        gravity compensation when ``compensate``; pybullet clears torques after each step, so
        they are applied every time. Stops at the first contact with ``stop_links`` (or the
        ground, with ``stop_on_ground``), checked after each step. The
        joint limits are pybullet's soft ones, or hard end stops with ``hard_limits``
        (Arm.check_limits); joints at a limit after any step count in Touch.limits."""
        arm, sim = self.arm, self.sim
        torques = np.asarray(torques, dtype=np.float64)
        touch = Touch(frozenset(), False)
        hold = arm.dynamics_state()
        limited = np.zeros(len(arm.joints), dtype=bool)
        for _ in range(steps):
            sim.apply_torques(arm.body, arm.joints, torques + hold if compensate else torques)
            sim.step()
            limited |= arm.check_limits(hard_limits)
            hold = arm.dynamics_state()
            touch = self.touch()
            if (touch.grounded and stop_on_ground) or touch.links & stop_links:
                break
        arm.sync()
        return Touch(touch.links, touch.grounded, int(np.count_nonzero(limited)))

    def move(
        self, targets, substeps: int, stop_links: frozenset[str], stop_on_ground: bool = True
    ) -> Touch:
        """Sweep the joints to ``targets`` in ``substeps`` straight joint-space pieces, checking
        contacts after each, and stop where the first contact happens, so a 0.15 rad step (0.2 m
        at the tip) cannot jump through the 0.1 m tube. When no arm point can travel far enough
        to reach the tube or the ground, the in-between checks are skipped."""
        start = self.arm.angles.copy()
        targets = np.asarray(targets, dtype=np.float64)
        if self._clear_of_everything(float(np.abs(targets - start) @ self.arm.sweep_radius)):
            substeps = 1
        touch = Touch(frozenset(), False)
        for i in range(1, substeps + 1):
            self.arm.set_angles(start + (targets - start) * (i / substeps))
            touch = self.touch()
            if (touch.grounded and stop_on_ground) or touch.links & stop_links:
                break
        return Touch(touch.links, touch.grounded, self.arm.limit_hits())
