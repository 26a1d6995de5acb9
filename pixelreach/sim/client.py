"""The one place that talks to pybullet: a client per env, never the module-level default.

Every pybullet function is called with this client's ``physicsClientId``, so two envs in one
process never share state (the panda-gym pattern). Everything above this layer works on numpy.
"""

from __future__ import annotations

import contextlib
import os
import sys

import numpy as np


def _import_quietly():
    """pybullet's C code prints its build date on stderr at import; keep CLI output clean."""
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 2)
    try:
        import pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)
    return pybullet


pybullet = _import_quietly()

RENDERERS = ("tiny", "egl")
GRAVITY = (0.0, 0.0, -9.8)  # m/s^2


class BulletSim:
    """One pybullet physics server (DIRECT by default, GUI on request)."""

    def __init__(self, gui: bool = False, renderer: str = "tiny", timestep: float = 1.0 / 240.0):
        self._id = -1  # before any raise: __del__ -> close() reads it
        if renderer not in RENDERERS:
            raise ValueError(f"renderer must be one of {RENDERERS}, got {renderer!r}")
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            # pybullet's GUI calls exit(1) when it finds no X server: fail here, catchably.
            raise RuntimeError(
                "the pybullet GUI (render_mode='human') needs a display and "
                "DISPLAY is not set; use render_mode='rgb_array' or None"
            )
        self.gui = gui
        self.timestep = timestep
        self._id = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self._id < 0:
            raise RuntimeError("could not start a pybullet physics server")
        self._egl_plugin = None
        self._renderer_flag = pybullet.ER_TINY_RENDERER
        if renderer == "egl":
            self._egl_plugin = self._load_egl()
            self._renderer_flag = pybullet.ER_BULLET_HARDWARE_OPENGL
        self.call(pybullet.setGravity, *GRAVITY)
        self.call(pybullet.setTimeStep, timestep)
        if gui:
            self.call(pybullet.configureDebugVisualizer, pybullet.COV_ENABLE_GUI, 0)

    def _load_egl(self) -> int:
        import pkgutil

        egl = pkgutil.get_loader("eglRenderer")
        plugin = -1
        if egl is not None:
            plugin = self.call(pybullet.loadPlugin, egl.get_filename(), "_eglRendererPlugin")
        if plugin < 0:
            plugin = self.call(pybullet.loadPlugin, "eglRendererPlugin")
        if plugin < 0:
            raise RuntimeError("renderer='egl' requested but the EGL plugin did not load")
        return plugin

    # -- plumbing -------------------------------------------------------------------------------
    def call(self, fn, *args, **kwargs):
        return fn(*args, physicsClientId=self._id, **kwargs)

    @property
    def connected(self) -> bool:
        return self._id >= 0

    def close(self) -> None:
        """Disconnect; safe to call more than once."""
        if self._id >= 0:
            with contextlib.suppress(pybullet.error):
                pybullet.disconnect(physicsClientId=self._id)
            self._id = -1

    def __del__(self):
        self.close()

    # -- bodies ---------------------------------------------------------------------------------
    def load_urdf(self, path: str, base_position=(0.0, 0.0, 0.0)) -> int:
        return self.call(
            pybullet.loadURDF,
            path,
            basePosition=base_position,
            useFixedBase=True,
            flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
        )

    def create_plane(self, size: float, rgba) -> int:
        """An infinite collision plane at z = 0, drawn as a large thin slab (TinyRenderer shows
        it)."""
        col = self.call(pybullet.createCollisionShape, pybullet.GEOM_PLANE)
        vis = self.call(
            pybullet.createVisualShape,
            pybullet.GEOM_BOX,
            halfExtents=[size / 2, size / 2, 0.005],
            visualFramePosition=[0, 0, -0.005],
            rgbaColor=list(rgba),
        )
        return self.call(pybullet.createMultiBody, 0.0, col, vis, [0.0, 0.0, 0.0])

    def create_cylinder(self, radius: float, length: float, position, rgba) -> int:
        col = self.call(
            pybullet.createCollisionShape, pybullet.GEOM_CYLINDER, radius=radius, height=length
        )
        vis = self.call(
            pybullet.createVisualShape,
            pybullet.GEOM_CYLINDER,
            radius=radius,
            length=length,
            rgbaColor=list(rgba),
        )
        return self.call(pybullet.createMultiBody, 0.0, col, vis, list(position))

    def create_marker(self, radius: float, position, rgba) -> int:
        """A sphere that is drawn but collides with nothing (a goal the camera can show)."""
        vis = self.call(
            pybullet.createVisualShape, pybullet.GEOM_SPHERE, radius=radius, rgbaColor=list(rgba)
        )
        return self.call(pybullet.createMultiBody, 0.0, -1, vis, list(position))

    def move_body(self, body: int, position) -> None:
        self.call(pybullet.resetBasePositionAndOrientation, body, list(position), [0, 0, 0, 1])

    def body_position(self, body: int) -> np.ndarray:
        return np.asarray(self.call(pybullet.getBasePositionAndOrientation, body)[0])

    def set_color(self, body: int, link: int, rgba) -> None:
        self.call(pybullet.changeVisualShape, body, link, rgbaColor=list(rgba))

    def no_collision(self, body_a: int, body_b: int, link_a: int = -1, link_b: int = -1) -> None:
        self.call(pybullet.setCollisionFilterPair, body_a, body_b, link_a, link_b, 0)

    # -- joints and links -----------------------------------------------------------------------
    def joints(self, body: int) -> list[tuple[int, str, str, float, float]]:
        """(index, joint name, child link name, lower, upper) for every joint of a body."""
        out = []
        for j in range(self.call(pybullet.getNumJoints, body)):
            info = self.call(pybullet.getJointInfo, body, j)
            out.append((j, info[1].decode(), info[12].decode(), info[8], info[9]))
        return out

    def set_joint_limits(self, body: int, joint: int, lower: float, upper: float) -> None:
        """Replace a joint's URDF limits (rad) in the physics' own limit constraint; getJointInfo
        keeps reporting the URDF's values."""
        self.call(
            pybullet.changeDynamics,
            body,
            joint,
            jointLowerLimit=float(lower),
            jointUpperLimit=float(upper),
        )

    def teleport_joint(self, body: int, joint: int, angle: float, velocity: float = 0.0) -> None:
        self.call(pybullet.resetJointState, body, joint, float(angle), float(velocity))

    def parents(self, body: int) -> list[int]:
        """Parent link index of every link (-1 = the base)."""
        n = self.call(pybullet.getNumJoints, body)
        return [self.call(pybullet.getJointInfo, body, j)[16] for j in range(n)]

    def joint_axes(self, body: int, joints: list[int]) -> np.ndarray:
        """(n, 3) joint axes in their child link frames."""
        return np.array([self.call(pybullet.getJointInfo, body, j)[13] for j in joints])

    def joint_states(self, body: int, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
        states = self.call(pybullet.getJointStates, body, joints)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def joint_positions(self, body: int, joints: list[int]) -> list[float]:
        """Joint angles (rad) as plain floats, for the per-physics-step checks."""
        return [s[0] for s in self.call(pybullet.getJointStates, body, joints)]

    def link_states(self, body: int, links: list[int]) -> list[tuple]:
        """pybullet's raw getLinkStates tuples (centre of mass at [0], link frame at [4], [5]);
        raw because torque control reads them on every physics step."""
        return self.call(pybullet.getLinkStates, body, links, computeForwardKinematics=True)

    @staticmethod
    def rotation(quaternion) -> np.ndarray:
        return np.asarray(pybullet.getMatrixFromQuaternion(quaternion)).reshape(3, 3)

    def link_pose(self, body: int, link: int) -> tuple[np.ndarray, np.ndarray]:
        """World position and 3x3 rotation of a link frame (its URDF link frame)."""
        state = self.call(pybullet.getLinkState, body, link, computeForwardKinematics=True)
        rot = np.asarray(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.asarray(state[4]), rot

    def touching_links(self, body_a: int, body_b: int, margin: float = 0.0) -> set[int]:
        """Links of body_b whose closest distance to body_a is at most ``margin`` (metres)."""
        points = self.call(pybullet.getClosestPoints, body_a, body_b, margin)
        return {p[4] for p in points if p[8] <= margin}

    # -- motors and dynamics (torque mode) ------------------------------------------------------
    def disable_motors(self, body: int, joints: list[int], friction: float = 0.0) -> None:
        """Turn the default velocity motors off so torques move the joints. A motor that holds
        velocity 0 with at most ``friction`` N·m is Coulomb friction (pybullet's usual trick)."""
        self.call(
            pybullet.setJointMotorControlArray,
            body,
            joints,
            pybullet.VELOCITY_CONTROL,
            targetVelocities=[0.0] * len(joints),
            forces=[float(friction)] * len(joints),
        )

    def mass(self, body: int, link: int) -> tuple[float, tuple[float, float, float]]:
        """A link's mass (kg) and principal inertia (kg m^2)."""
        info = self.call(pybullet.getDynamicsInfo, body, link)
        return info[0], tuple(info[2])

    def set_mass(self, body: int, link: int, mass: float, inertia) -> None:
        self.call(
            pybullet.changeDynamics,
            body,
            link,
            mass=float(mass),
            localInertiaDiagonal=[float(v) for v in inertia],
        )

    def apply_torques(self, body: int, joints: list[int], torques) -> None:
        """Joint torques (N·m) for the next stepSimulation only: pybullet clears them after it."""
        self.call(
            pybullet.setJointMotorControlArray,
            body,
            joints,
            pybullet.TORQUE_CONTROL,
            forces=list(map(float, torques)),
        )

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.call(pybullet.stepSimulation)

    # -- camera ---------------------------------------------------------------------------------
    def render(
        self,
        width: int,
        height: int,
        view: list[float],
        projection: list[float],
        light_direction=(0.5, -0.1, 0.9),
    ) -> object:
        """The raw RGBA pixels of getCameraImage; the camera package turns them into uint8 RGB.

        Reads the scene only: rendering never steps the physics.
        """
        _, _, rgba, _, _ = self.call(
            pybullet.getCameraImage,
            width,
            height,
            view,
            projection,
            lightDirection=list(light_direction),
            shadow=0,
            renderer=self._renderer_flag,
            flags=pybullet.ER_NO_SEGMENTATION_MASK,
        )
        return rgba
