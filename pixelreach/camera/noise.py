"""What a real camera adds to a rendered frame: a colour cast and sensor noise."""

from __future__ import annotations

import numpy as np


def perturb_frame(
    frame: np.ndarray, color_gain, noise_std: float, rng: np.random.Generator
) -> np.ndarray:
    """(H, W, 3) uint8 with each channel scaled by ``color_gain`` and Gaussian noise of
    ``noise_std`` (0-255 units) added, rounded and clipped back to uint8; a new array."""
    out = frame.astype(np.float32)
    out *= np.asarray(color_gain, dtype=np.float32)
    if noise_std > 0:
        out += rng.normal(0.0, noise_std, size=out.shape).astype(np.float32)
    np.rint(out, out=out)
    return np.clip(out, 0, 255).astype(np.uint8)
