"""Pinhole camera maths in the OpenGL conventions pybullet's renderer expects (no pybullet here)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

MIN_PIXELS = 8  # per side: smaller frames show nothing of the arm
MAX_PIXELS = 1024  # per side: TinyRenderer's cost grows with the area (a 1024^2 frame takes ~0.1 s)
MAX_METRES = 100.0  # eye and look-at within this box around the origin; the world is ~2 m across
MOUNTS = ("world", "gripper")


def _point(value):
    """A list of floats from any sequence of numbers; anything else is left for validate()."""
    numbers = isinstance(value, (list, tuple)) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
    )
    return [float(v) for v in value] if numbers else value


@dataclass
class CameraSpec:
    """The side camera of the original world: 3 m from the arm's plane, looking along +y.

    The one declaration of the camera's parameters: PixelReachEnv's ``camera=`` keyword and the
    ``env.camera`` config group both build this.
    """

    width: int = 64
    """Image width (pixels); the network input width (the original's INPUT_WIDTH)."""
    height: int = 64
    """Image height (pixels) (INPUT_HEIGHT)."""
    eye: list[float] = field(default_factory=lambda: [0.5, -3.0, 0.85])
    """Camera position (metres)."""
    target: list[float] = field(default_factory=lambda: [0.5, 0.0, 0.85])
    """Point the camera looks at (metres)."""
    up: list[float] = field(default_factory=lambda: [0.0, 0.0, 1.0])
    """Image up direction (unit-free; need not be normalised)."""
    fov: float = 60.0
    """Vertical field of view (degrees)."""
    near: float = 0.1
    """Near clip plane (metres)."""
    far: float = 100.0
    """Far clip plane (metres)."""
    mount: str = "world"
    """What eye, target and up are given in: world = the world's frame, a fixed camera;
    gripper = offsets from the gripper's centre (the tip on the point task) in the arm's
    heading, +x along the arm away from the base: a level camera carried on the wrist."""

    def __post_init__(self):
        self.eye, self.target, self.up = _point(self.eye), _point(self.target), _point(self.up)

    def validate(self, prefix: str = "camera.") -> CameraSpec:
        """Raise ValueError ``<key>=<value> <bound>`` for the first bad field; return self."""

        def require(name: str, ok: bool, bound: str) -> None:
            if not ok:
                raise ValueError(f"{prefix}{name}={getattr(self, name)!r} {bound}")

        for name in ("width", "height"):
            value = getattr(self, name)
            ok = isinstance(value, int) and not isinstance(value, bool)
            require(
                name,
                ok and MIN_PIXELS <= value <= MAX_PIXELS,
                f"must be a whole number in [{MIN_PIXELS}, {MAX_PIXELS}]",
            )
        for name in ("eye", "target", "up"):
            v = np.asarray(getattr(self, name), dtype=object)
            ok = v.shape == (3,) and all(isinstance(x, (int, float)) for x in v)
            ok = ok and all(np.isfinite(float(x)) and abs(x) <= MAX_METRES for x in v)
            require(name, ok, f"must be 3 finite numbers within ±{MAX_METRES:g} m")
        forward = np.subtract(self.target, self.eye)
        require("target", np.linalg.norm(forward) >= 1e-3, "must be at least 1 mm from the eye")
        require(
            "up",
            np.linalg.norm(np.cross(forward, self.up)) > 1e-6 * np.linalg.norm(self.up)
            and np.linalg.norm(self.up) > 0,
            "must not be zero or parallel to the view direction",
        )
        require(
            "fov",
            isinstance(self.fov, (int, float)) and 1.0 <= self.fov <= 170.0,
            "must be in [1, 170] degrees",
        )
        require(
            "near",
            isinstance(self.near, (int, float)) and 0 < self.near < self.far,
            "must be > 0 and below far",
        )
        require("far", isinstance(self.far, (int, float)) and self.far <= 1e4, "must be <= 10000")
        require("mount", self.mount in MOUNTS, f"must be one of {', '.join(MOUNTS)}")
        return self

    @property
    def aspect(self) -> float:
        return self.width / self.height


@dataclass
class TopCameraSpec(CameraSpec):
    """A camera looking straight down on the arm's base, +x up the image and +y to its left.

    Its defaults see the whole reachable floor (radius 1.55 m at the tube's top, 0.15 m: the
    frame's half side is 1.6 m there), so a second camera needs no pose to watch any tube
    placement; any field may still be set, as for CameraSpec.
    """

    eye: list[float] = field(default_factory=lambda: [0.0, 0.0, 3.6])
    """Camera position (metres): 3.6 m above the base."""
    target: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Point the camera looks at (metres): the base's foot."""
    up: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0])
    """Image up direction: +x, the arm's rest reach direction."""
    fov: float = 50.0
    """Vertical field of view (degrees)."""


def carried(spec: CameraSpec, at) -> CameraSpec:
    """The world pose of a gripper-mounted ``spec`` whose mount point is ``at`` (metres): its
    offsets turned about the vertical by the mount's azimuth around the base (the arm's
    heading), then moved to ``at``."""
    at = np.asarray(at, dtype=np.float64)
    heading = math.atan2(at[1], at[0])
    c, s = math.cos(heading), math.sin(heading)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    eye, target, up = (
        turn @ np.asarray(v, dtype=np.float64) for v in (spec.eye, spec.target, spec.up)
    )
    return replace(spec, eye=list(eye + at), target=list(target + at), up=list(up), mount="world")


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
