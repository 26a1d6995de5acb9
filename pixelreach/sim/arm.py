"""The two-link arm of the original world, loaded from its URDF asset."""

from __future__ import annotations

from importlib import resources

import numpy as np

from pixelreach.sim.client import GRAVITY, BulletSim
from pixelreach.sim.geometry import oriented_box_aabb

URDF = str(resources.files("pixelreach.sim") / "assets" / "arm.urdf")

# The probe at the gripper's centre: the original measured distance and ground contact with it.
MIDDLE_OFFSET = np.array([0.0, 0.0, 0.76])  # from the joint2 pivot, metres
MIDDLE_HALF = np.array([0.005, 0.005, 0.035])  # half sizes, metres
TIP_OFFSET = np.array([0.0, 0.0, 0.795])  # far end of gripper_middle, metres

ARM_LINKS = (
    "base",
    "joint1",
    "link1",
    "joint2",
    "link2",
    "gripperbase",
    "gripper_middle",
    "gripper_left",
    "gripper_right",
)
# Farthest any arm point lies from each joint's axis, metres (fingertips: 0.71 + 0.87 m from
# joint1). Turning a joint by dq moves no point further than radius * dq.
SWEEP_RADIUS = {"base": 1.9, "joint1": 1.65, "joint2": 0.95}
REST_POSE = {"base": 0.0, "joint1": 0.0, "joint2": 0.25}  # radians (the original's resetPos)
BASE_LIMIT = 0.75  # the URDF's base joint range is ±0.75 rad
LINK1, LINK2 = 0.71, 0.795  # joint1 to joint2 and joint2 to the tip, metres
PIVOT_Z = 0.30  # joint1's pivot height, metres (x = 0)
JOINT_RANGE = (-0.75, 2.0)  # the URDF's joint1 and joint2 limits, radians
# rad: a joint this close to a limit counts as at it (clamps land exactly on it; pybullet's soft
# limit holds a joint pushed into it a hair past)
LIMIT_TOL = 1e-6


class Arm:
    """Joint bookkeeping and link geometry. Motion is kinematic (teleport and hold) in position
    and velocity control; in torque control pybullet's dynamics move the joints."""

    def __init__(self, sim: BulletSim, dof: int = 2, base_limit: float = BASE_LIMIT):
        if dof not in (2, 3):
            raise ValueError(f"dof must be 2 or 3, got {dof}")
        if not 0 < base_limit <= np.pi:
            raise ValueError(f"base_limit must be in (0, pi] rad, got {base_limit}")
        self.sim = sim
        self.body = sim.load_urdf(URDF)
        joints = {name: (idx, child, lo, hi) for idx, name, child, lo, hi in sim.joints(self.body)}
        self.link_names = {-1: "world"} | {idx: child for idx, child, _, _ in joints.values()}
        self.link_index = {name: idx for idx, name in self.link_names.items()}
        # dof=2 locks the base at 0 (the original's LOCKBASE): only joint1 and joint2 move.
        self.joint_names = ("base", "joint1", "joint2") if dof == 3 else ("joint1", "joint2")
        self.joints = [joints[n][0] for n in self.joint_names]
        self.lower = np.array([joints[n][2] for n in self.joint_names])
        self.upper = np.array([joints[n][3] for n in self.joint_names])
        if base_limit != BASE_LIMIT:
            # The clamps of position/velocity control read lower/upper; torque control meets
            # pybullet's own limit constraint, which changeDynamics moves too.
            sim.set_joint_limits(self.body, joints["base"][0], -base_limit, base_limit)
            if "base" in self.joint_names:
                self.lower[0], self.upper[0] = -base_limit, base_limit
        # a joint within LIMIT_TOL of a limit is at it
        bands = zip(self.lower.tolist(), self.upper.tolist(), strict=True)
        self._bands = [(lo + LIMIT_TOL, hi - LIMIT_TOL) for lo, hi in bands]
        self.sweep_radius = np.array([SWEEP_RADIUS[n] for n in self.joint_names])
        self._all_joints = [joints[n][0] for n in ("base", "joint1", "joint2")]
        self._middle = self.link_index["gripper_middle"]
        self.angles = np.zeros(len(self.joints))
        self.velocities = np.zeros(len(self.joints))  # rad/s, as the physics has them
        self._pose: tuple | None = None  # gripper_middle's (frame, aabb) until the joints move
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
        return np.array([REST_POSE[n] for n in self.joint_names])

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
        """Motors off on the controlled joints (the base stays locked with dof=2), with Coulomb
        friction of ``friction`` N·m."""
        self.sim.disable_motors(self.body, self.joints, friction)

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
            box = oriented_box_aabb(*frame, MIDDLE_OFFSET, MIDDLE_HALF)
            self._pose = (frame, box)
        return box

    def tip(self) -> np.ndarray:
        pos, rot = self.middle_frame()
        return pos + rot @ TIP_OFFSET
