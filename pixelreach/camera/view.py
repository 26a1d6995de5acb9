"""Pinhole camera maths in the OpenGL conventions pybullet's renderer expects (no pybullet here)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraSpec:
    """The side camera of the original world (reference §1.3): 3 m from the arm plane."""

    width: int = 64  # image width, pixels
    height: int = 64  # image height, pixels
    eye: tuple[float, float, float] = (0.5, -3.0, 0.85)  # camera position, metres
    target: tuple[float, float, float] = (0.5, 0.0, 0.85)  # point looked at, metres (along +y)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)  # image up direction
    fov: float = 60.0  # vertical field of view, degrees
    near: float = 0.1  # near clip plane, metres
    far: float = 100.0  # far clip plane, metres

    def __post_init__(self):
        if self.width < 8 or self.height < 8:
            raise ValueError(
                f"camera width/height must be >= 8 pixels, got {self.width}x{self.height}"
            )
        if not 1.0 <= self.fov <= 170.0:
            raise ValueError(f"camera fov must be in [1, 170] degrees, got {self.fov}")

    @property
    def aspect(self) -> float:
        return self.width / self.height


def view_matrix(spec: CameraSpec) -> np.ndarray:
    """4x4 world-to-camera matrix (gluLookAt)."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (spec.eye, spec.target, spec.up))
    forward = target - eye
    forward /= np.linalg.norm(forward)
    side = np.cross(forward, up)
    side /= np.linalg.norm(side)
    true_up = np.cross(side, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def projection_matrix(spec: CameraSpec) -> np.ndarray:
    """4x4 perspective matrix (gluPerspective, vertical fov)."""
    f = 1.0 / np.tan(np.radians(spec.fov) / 2.0)
    n, fa = spec.near, spec.far
    m = np.zeros((4, 4))
    m[0, 0] = f / spec.aspect
    m[1, 1] = f
    m[2, 2] = (fa + n) / (n - fa)
    m[2, 3] = 2.0 * fa * n / (n - fa)
    m[3, 2] = -1.0
    return m


def gl_list(m: np.ndarray) -> list[float]:
    """Column-major 16 floats, the layout getCameraImage takes."""
    return [float(x) for x in m.T.reshape(-1)]


def project(spec: CameraSpec, points) -> np.ndarray:
    """Pixel (column, row) of world points; row 0 is the top of the image."""
    pts = np.atleast_2d(np.asarray(points, dtype=np.float64))
    homo = np.c_[pts, np.ones(len(pts))]
    clip = (projection_matrix(spec) @ view_matrix(spec) @ homo.T).T
    ndc = clip[:, :2] / clip[:, 3:4]
    col = (ndc[:, 0] + 1.0) / 2.0 * spec.width
    row = (1.0 - ndc[:, 1]) / 2.0 * spec.height
    return np.c_[col, row]
