"""The sim gap, as the course page frames it: the ways a "real" arm differs from the simulated one.

A ``SimGap`` is one concrete perturbed arm. ``PRESETS`` name a few, from ``none`` (the clean sim)
to ``harsh``. An env built with ``sim_gap=<name>`` runs that arm for good (evaluation on the "real"
arm); ``domain_randomization`` instead draws a new arm every episode with ``sample``, each
quantity uniform within the preset's deviation either side of the nominal arm (training).

Pure data and numpy: the env applies the actuation and camera parts, ``pixelreach.sim`` the
masses and friction.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace

import numpy as np


@dataclass(frozen=True)
class SimGap:
    """One perturbed arm; the defaults are the nominal (simulated) arm."""

    gain: float = 1.0  # actuation gain on each commanded increment (x)
    offset: float = 0.0  # bias added to each commanded increment (fraction of one increment)
    latency: int = 0  # actions take effect this many agent steps late (steps)
    eye_shift: tuple[float, float, float] = (0.0, 0.0, 0.0)  # camera position error (metres)
    target_shift: tuple[float, float, float] = (0.0, 0.0, 0.0)  # look-at point error (metres)
    fov_shift: float = 0.0  # field-of-view error (degrees)
    color_gain: tuple[float, float, float] = (1.0, 1.0, 1.0)  # per-channel RGB gain (x)
    pixel_noise: float = 0.0  # Gaussian pixel noise std, fresh every frame (0-255 units)
    mass_scale: float = 1.0  # link masses and inertias (x); torque control only
    friction: float = 0.0  # Coulomb joint friction (N·m); torque control only

    def __post_init__(self):
        if self.latency < 0 or int(self.latency) != self.latency:
            raise ValueError(f"sim gap latency must be a whole number >= 0, got {self.latency!r}")
        if self.gain <= 0 or self.mass_scale <= 0:
            raise ValueError("sim gap gain and mass_scale must be > 0")
        if self.pixel_noise < 0 or self.friction < 0:
            raise ValueError("sim gap pixel_noise and friction must be >= 0")
        if min(self.color_gain) < 0:
            raise ValueError("sim gap color_gain must be >= 0")

    @property
    def camera_moved(self) -> bool:
        return any(self.eye_shift) or any(self.target_shift) or self.fov_shift != 0.0

    @property
    def frame_changed(self) -> bool:
        return self.color_gain != (1.0, 1.0, 1.0) or self.pixel_noise > 0.0

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, saved: dict) -> SimGap:
        """Inverse of to_dict, also for JSON/YAML copies whose tuples came back as lists."""
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in saved.items()})


NOMINAL = SimGap()

# Scale: at the camera's 3 m, one 64x64 pixel is ~5.4 cm, so eye shifts of 3 / 6 / 12 cm move the
# image by about 0.5 / 1 / 2 pixels. Offsets are fractions of one increment: 0.1 of the 0.15 rad
# position step is a 0.015 rad bias per action.
PRESETS: dict[str, SimGap] = {
    "none": NOMINAL,
    "mild": SimGap(
        gain=0.9,
        offset=0.05,
        latency=0,
        eye_shift=(0.03, 0.03, -0.03),
        target_shift=(0.0, 0.0, 0.02),
        fov_shift=1.5,
        color_gain=(1.05, 0.97, 0.93),
        pixel_noise=3.0,
        mass_scale=1.15,
        friction=0.5,
    ),
    "default": SimGap(
        gain=0.8,
        offset=0.1,
        latency=1,
        eye_shift=(0.06, 0.06, -0.06),
        target_shift=(0.0, 0.0, 0.04),
        fov_shift=3.0,
        color_gain=(1.1, 0.95, 0.85),
        pixel_noise=6.0,
        mass_scale=1.3,
        friction=1.0,
    ),
    "harsh": SimGap(
        gain=0.65,
        offset=0.2,
        latency=2,
        eye_shift=(0.12, 0.12, -0.12),
        target_shift=(0.0, 0.0, 0.08),
        fov_shift=6.0,
        color_gain=(1.25, 0.85, 0.7),
        pixel_noise=12.0,
        mass_scale=1.6,
        friction=2.5,
    ),
}
PRESETS["real"] = PRESETS["default"]  # the lesson's word for it
DEFAULT = "default"


def resolve(name) -> str | None:
    """A preset name from what a user wrote: None/False/"false" -> None (clean), True/"true"/
    "real" -> the default preset; an unknown name raises ValueError listing the presets."""
    if name is None or name is False or (isinstance(name, str) and name.lower() in ("false", "")):
        return None
    if name is True or (isinstance(name, str) and name.lower() == "true"):
        return DEFAULT
    if name not in PRESETS:
        raise ValueError(f"unknown sim gap preset {name!r}; choose one of {', '.join(PRESETS)}")
    return DEFAULT if name == "real" else name


def sample(radius: SimGap, rng: np.random.Generator) -> SimGap:
    """A random arm for domain randomization: every quantity uniform in nominal +- the preset's
    deviation from nominal (latency a whole number of steps in [0, preset]; noise and friction in
    [0, preset])."""
    drawn = {}
    for f in fields(SimGap):
        nominal, far = getattr(NOMINAL, f.name), getattr(radius, f.name)
        if f.name == "latency":
            drawn[f.name] = int(rng.integers(0, far + 1))
        elif f.name in ("pixel_noise", "friction"):
            drawn[f.name] = float(rng.uniform(0.0, far))
        elif isinstance(nominal, tuple):
            dev = np.abs(np.subtract(far, nominal))
            drawn[f.name] = tuple(float(v) for v in np.add(nominal, rng.uniform(-dev, dev)))
        else:
            dev = abs(far - nominal)
            drawn[f.name] = float(nominal + rng.uniform(-dev, dev))
    return replace(NOMINAL, **drawn)
