"""What the agent sees: the side camera's frame (the original's), or the lesson's state vector."""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np

from pixelreach.camera import (
    CameraSpec,
    carried,
    gl_list,
    perturb_frame,
    projection_matrix,
    to_rgb_uint8,
    view_matrix,
)
from pixelreach.env.simgap import SimGap
from pixelreach.sim import BulletSim, Robot, World

# State bounds: angles (rad), joint velocities (rad/s, clipped), target position (m). Finite, as
# Gymnasium's checker asks; the arm never comes near 50 rad/s at these torques.
STATE_BOUNDS = (np.pi, 50.0, 5.0)


def framed(spec: CameraSpec, robot: type[Robot]) -> CameraSpec:
    """``spec`` with the robot's framing in the pose fields it leaves at its class's defaults:
    the robot's wrist view for a gripper mount, its side view for the side camera (the top
    camera keeps its own, the whole floor). A field the config sets, or one the framing does
    not change, is left as it is."""
    if spec.mount == "gripper":
        framing = robot.wrist_camera
    elif type(spec) is CameraSpec:
        framing = robot.side_camera
    else:
        return spec
    default = type(spec)()
    changes = {
        key: value
        for key, value in framing.items()
        if getattr(spec, key) == getattr(default, key) and value != getattr(spec, key)
    }
    return replace(spec, **changes) if changes else spec


class Camera:
    """The nominal camera and the one that renders (a sim gap may move it), as GL matrices.

    A gripper-mounted camera (``spec.mount``) is posed again at every frame from ``mount``, a
    callable giving the gripper's centre (x, y, z) in metres.
    """

    def __init__(self, sim: BulletSim, spec: CameraSpec, render_size: int, mount=None):
        self.sim, self.spec, self.render_size = sim, spec, render_size
        self.mount = mount if spec.mount == "gripper" else None
        self.aim(spec)

    def aim(self, spec: CameraSpec) -> None:
        self.pose = spec  # nominal, or moved by a sim gap; a carried camera's offsets
        self.view = gl_list(view_matrix(spec))
        self.proj = gl_list(projection_matrix(spec))
        self.big = replace(spec, width=self.render_size, height=self.render_size)
        self.big_proj = gl_list(projection_matrix(self.big))

    def set_gap(self, gap: SimGap) -> None:
        spec = self.spec
        if gap.camera_moved:
            spec = replace(
                spec,
                eye=list(np.add(spec.eye, gap.eye_shift)),
                target=list(np.add(spec.target, gap.target_shift)),
                fov=spec.fov + gap.fov_shift,
            )
        self.aim(spec)

    def _view(self) -> list[float]:
        if self.mount is None:
            return self.view
        return gl_list(view_matrix(carried(self.pose, self.mount())))

    def frame(self) -> np.ndarray:
        """The observation: (height, width, 3) uint8 from the rendering camera."""
        w, h = self.spec.width, self.spec.height
        return to_rgb_uint8(self.sim.render(w, h, self._view(), self.proj), w, h)

    def view_frame(self) -> np.ndarray:
        """render()'s larger rgb_array view from the same pose."""
        n = self.render_size
        return to_rgb_uint8(self.sim.render(n, n, self._view(), self.big_proj), n, n)


class Pixels:
    """The camera's frame, with the sim gap's colour cast and sensor noise when in force; with a
    second camera, both frames stacked as channels (H, W, 6), each perturbed alike."""

    def __init__(self, camera: Camera, rng, camera2: Camera | None = None):
        self.camera, self.rng = camera, rng  # rng: a callable returning the env's np_random
        self.camera2 = camera2
        spec = camera.spec
        channels = 3 if camera2 is None else 6
        self.space = gym.spaces.Box(0, 255, (spec.height, spec.width, channels), np.uint8)
        self.gap: SimGap | None = None

    def set_gap(self, gap: SimGap) -> None:
        self.gap = gap if gap.frame_changed else None

    def _frame(self, camera: Camera) -> np.ndarray:
        frame, gap = camera.frame(), self.gap
        if gap is not None:
            frame = perturb_frame(frame, gap.color_gain, gap.pixel_noise, self.rng())
        return frame

    def __call__(self) -> np.ndarray:
        frame = self._frame(self.camera)
        if self.camera2 is None:
            return frame
        return np.concatenate([frame, self._frame(self.camera2)], axis=2)


class State:
    """Joint angles (rad), joint velocities (rad/s) and the target's position (m), float32;
    with ``reach_point``, also the target minus that point (m), the offset the reach closes."""

    def __init__(self, world: World, target, reach_point=None):
        self.arm, self.target = world.arm, target  # target: a callable giving (x, y, z)
        self.reach_point = reach_point  # a callable giving (x, y, z), or None
        n = len(self.arm.joints)
        angle, speed, where = STATE_BOUNDS
        places = 3 if reach_point is None else 6
        high = np.array([angle] * n + [speed] * n + [where] * places, np.float32)
        self.space = gym.spaces.Box(-high, high, dtype=np.float32)

    def set_gap(self, gap: SimGap) -> None:
        pass

    def __call__(self) -> np.ndarray:
        a, space = self.arm, self.space
        parts = [a.angles, a.velocities, self.target()]
        if self.reach_point is not None:
            parts.append(np.subtract(parts[-1], self.reach_point()))
        state = np.concatenate(parts).astype(np.float32)
        return np.clip(state, space.low, space.high)
