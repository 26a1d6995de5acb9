"""DrQ's random-shift augmentation on uint8 (B, H, W, C) image batches."""

from __future__ import annotations

import numpy as np


def random_shift(frames: np.ndarray, shift: int, rng: np.random.Generator) -> np.ndarray:
    """Pad each image by ``shift`` pixels (edge replication) and crop back at a random offset,
    drawn independently per sample from ``rng``: every output pixel is its source pixel moved
    by at most ±shift rows and columns (clamped at the border). shift 0 returns ``frames``."""
    if shift == 0:
        return frames
    b, h, w, _ = frames.shape
    padded = np.pad(frames, ((0, 0), (shift, shift), (shift, shift), (0, 0)), mode="edge")
    dy = rng.integers(0, 2 * shift + 1, size=b)
    dx = rng.integers(0, 2 * shift + 1, size=b)
    # One slice per sample: a (B, H, W) fancy index gathered pixel by pixel, 7x slower.
    return np.stack([p[y : y + h, x : x + w] for p, y, x in zip(padded, dy, dx, strict=True)])
