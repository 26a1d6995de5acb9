"""A robot of the registry (sim/robots/), loaded from its URDF: joint bookkeeping, the
torque arm's dynamics and the probe's geometry."""

from __future__ import annotations

import numpy as np

from pixelreach.sim.client import GRAVITY, BulletSim
from pixelreach.sim.geometry import oriented_box_aabb
from pixelreach.sim.robots import DEFAULT, ROBOTS, Robot

# rad: a joint this close to a limit counts as at it (clamps land exactly on it; pybullet's soft
# limit holds a joint pushed into it a hair past)
LIMIT_TOL = 1e-6


class Arm:
    """Joint bookkeeping and link geometry. Motion is kinematic (teleport and hold) in position
    and velocity control; in torque control pybullet's dynamics move the joints."""

    def __init__(
        self, sim: BulletSim, dof: int = 2, base_limit: float | None = None, robot: str = DEFAULT
    ):
        self.robot: type[Robot] = ROBOTS[robot]
        r = self.robot
        if dof not in r.controlled:
            raise ValueError(f"dof must be one of {', '.join(map(str, r.controlled))}, got {dof}")
        base_limit = r.base_limit if base_limit is None else base_limit
        if not 0 < base_limit <= np.pi:
            raise ValueError(f"base_limit must be in (0, pi] rad, got {base_limit}")
        self.sim = sim
        self.body = sim.load_urdf(r.urdf)
        joints = {name: (idx, child, lo, hi) for idx, name, child, lo, hi in sim.joints(self.body)}
        self.link_names = {-1: "world"} | {idx: child for idx, child, _, _ in joints.values()}
        self.link_index = {name: idx for idx, name in self.link_names.items()}
        self.joint_names = r.controlled[dof]  # the joints left out stay locked at 0
        self.joints = [joints[n][0] for n in self.joint_names]
        self.lower = np.array([joints[n][2] for n in self.joint_names])
        self.upper = np.array([joints[n][3] for n in self.joint_names])
        if base_limit != r.base_limit:
            # The clamps of position/velocity control read lower/upper; torque control meets
            # pybullet's own limit constraint, which changeDynamics moves too.
            sim.set_joint_limits(self.body, joints[r.base_joint][0], -base_limit, base_limit)
            if r.base_joint in self.joint_names:
                i = self.joint_names.index(r.base_joint)
                self.lower[i], self.upper[i] = -base_limit, base_limit
        # a joint within LIMIT_TOL of a limit is at it
        bands = zip(self.lower.tolist(), self.upper.tolist(), strict=True)
        self._bands = [(lo + LIMIT_TOL, hi - LIMIT_TOL) for lo, hi in bands]
        self.sweep_radius = np.array([r.sweep_radius[n] for n in self.joint_names])
        self._all_joints = [joints[n][0] for n in r.joints]
        self._middle = self.link_index[r.probe_link]
        self.angles = np.zeros(len(self.joints))
        self.velocities = np.zeros(len(self.joints))  # rad/s, as the physics has them
        self._pose: tuple | None = None  # the probe link's (frame, aabb) until the joints move
        self._init_dynamics()
        self.reset()

    def _init_dynamics(self) -> None:
        """The nominal masses, kept as the controller's model of the arm: gravity compensation
        uses them even when a sim gap makes the simulated links heavier."""
        parents = self.sim.parents(self.body)
        self._links = list(range(len(parents)))
        self._nominal = [self.sim.mass(self.body, link) for link in self._links]
        masses = np.array([m for m, _ in self._nominal])
        below = np.zeros((len(self.joints), len(self._links)))  # links each joint carries
        for row, joint in enumerate(self.joints):
            for link in self._links:
                up = link
                while up not in (-1, joint):
                    up = parents[up]
                below[row, link] = up == joint
        self._carried = below * masses  # (joints, links) kg
        self._carried_mass = self._carried.sum(axis=1)  # kg
        self._axes = self.sim.joint_axes(self.body, self.joints).tolist()  # local, per joint
        self._gravity = np.array(GRAVITY)
        self.mass_scale = 1.0

    @property
    def rest_angles(self) -> np.ndarray:
        return np.array([self.robot.rest_pose[n] for n in self.joint_names])

    def reset(self, angles=None) -> None:
        for j in self._all_joints:
            self.sim.teleport_joint(self.body, j, 0.0)
        self.set_angles(self.rest_angles if angles is None else angles)
        self.velocities = np.zeros(len(self.joints))

    def set_angles(self, angles) -> None:
        self.angles = np.array(angles, dtype=np.float64)
        self._pose = None
        for j, a in zip(self.joints, self.angles, strict=True):
            self.sim.teleport_joint(self.body, j, a)

    def read_angles(self) -> tuple[np.ndarray, np.ndarray]:
        """Angles and velocities as the physics has them (torque mode)."""
        return self.sim.joint_states(self.body, self.joints)

    # -- dynamics (torque control) --------------------------------------------------------------
    def set_state(self, angles, velocities) -> None:
        self.angles = np.array(angles, dtype=np.float64)
        self.velocities = np.array(velocities, dtype=np.float64)
        self._pose = None
        for j, a, v in zip(self.joints, self.angles, self.velocities, strict=True):
            self.sim.teleport_joint(self.body, j, a, v)

    def sync(self) -> None:
        """Read back where the physics moved the joints."""
        self.angles, self.velocities = self.read_angles()
        self._pose = None

    def limit_hits(self, angles=None) -> int:
        """How many controlled joints are at (or past) a limit."""
        q = (self.angles if angles is None else np.asarray(angles)).tolist()
        # plain floats: numpy costs ~6 us on three joints, on every kinematic step
        bands = zip(q, self._bands, strict=True)
        return sum(1 for a, (low, high) in bands if a <= low or a >= high)

    def check_limits(self, hard: bool = False) -> np.ndarray:
        """Which controlled joints are at or past a limit now (torque control, after a physics
        step); ``hard`` first puts a joint found past one back on it.

        pybullet turns the URDF's <limit> into a joint-limit constraint that acts with the
        motors off too, but softly: driven at full torque from 1 rad, joint2 overshoots 2.0 rad
        by ~0.04 rad at 20 N·m (~0.17 rad at 1000 N·m) and is pushed back. A hard stop moves
        the joint onto the limit and drops its outward velocity (an inelastic end stop)."""
        if not hard:  # plain floats: numpy costs more than the comparisons on 2-3 joints
            q = self.sim.joint_positions(self.body, self.joints)
            bands = zip(q, self._bands, strict=True)
            return np.array([a <= low or a >= high for a, (low, high) in bands])
        q, v = self.read_angles()
        over, under = q > self.upper, q < self.lower
        for i in np.flatnonzero(over | under):
            limit = self.upper[i] if over[i] else self.lower[i]
            outward = v[i] > 0 if over[i] else v[i] < 0
            self.sim.teleport_joint(self.body, self.joints[i], limit, 0.0 if outward else v[i])
            q[i] = limit
            self._pose = None
        return (q <= self.lower + LIMIT_TOL) | (q >= self.upper - LIMIT_TOL)

    def torque_mode(self, friction: float = 0.0) -> None:
        """Motors off on the controlled joints (the others stay locked), with Coulomb friction of
        ``friction`` N·m on top of the robot's own."""
        self.sim.disable_motors(self.body, self.joints, self.robot.friction + friction)

    def scale_mass(self, scale: float) -> None:
        """Every link's mass and inertia times ``scale`` of the URDF's (uniformly denser links)."""
        if scale == self.mass_scale:
            return
        for link, (mass, inertia) in zip(self._links, self._nominal, strict=True):
            self.sim.set_mass(self.body, link, mass * scale, [i * scale for i in inertia])
        self.mass_scale = scale

    def dynamics_state(self) -> np.ndarray:
        """From one getLinkStates call: the joint torques (N·m) that hold the *nominal* arm still
        against gravity; gripper_middle's frame, read by the same call, is kept for the contact
        check.

        Gravity is along z, so joint j needs -g_z (a_x m_y - a_y m_x), with a its world axis and
        m = sum_i m_i (c_i - p_j) over the links i it carries (c_i their centres of mass).
        """
        states = self.sim.link_states(self.body, self._links)
        moment = (self._carried @ np.array([s[0] for s in states])).tolist()
        gz = float(self._gravity[2])
        torques = []
        # plain floats (the same IEEE arithmetic as numpy's scalars, at a fraction of the cost)
        rows = zip(self.joints, self._axes, moment, self._carried_mass.tolist(), strict=True)
        for j, (ax, ay, az), (m_x, m_y, _), mass in rows:
            px, py, _ = states[j][4]
            x, y, z, w = states[j][5]
            # the local axis v rotated by the frame's quaternion q: v + 2w (q x v) + 2 q x (q x v)
            cx, cy, cz = y * az - z * ay, z * ax - x * az, x * ay - y * ax
            wx = ax + 2 * (w * cx + y * cz - z * cy)
            wy = ay + 2 * (w * cy + z * cx - x * cz)
            mx = m_x - mass * px
            my = m_y - mass * py
            torques.append(-gz * (wx * my - wy * mx))
        middle = states[self._middle]
        frame = (np.asarray(middle[4]), self.sim.rotation(middle[5]))
        self._pose = (frame, None)  # read after the physics step: the pose as it is now
        return np.array(torques)

    def gravity_compensation(self) -> np.ndarray:
        """Joint torques (N·m) that hold the nominal arm still against gravity where it is."""
        return self.dynamics_state()

    # -- geometry -------------------------------------------------------------------------------
    # A kinematic step reads gripper_middle's pose three times (before the move, after it, for
    # the reward): it is read from pybullet once per pose and kept until the joints move.
    def middle_frame(self) -> tuple[np.ndarray, np.ndarray]:
        if self._pose is None:
            self._pose = (self.sim.link_pose(self.body, self._middle), None)
        return self._pose[0]

    def middle_aabb(self) -> np.ndarray:
        frame = self.middle_frame()
        box = self._pose[1]
        if box is None:
            box = oriented_box_aabb(*frame, self.robot.probe_offset, self.robot.probe_half)
            self._pose = (frame, box)
        return box

    def tip(self) -> np.ndarray:
        pos, rot = self.middle_frame()
        return pos + rot @ self.robot.tip_offset
