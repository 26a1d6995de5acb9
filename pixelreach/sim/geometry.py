"""Axis-aligned boxes: the original measured everything with link bounding boxes."""

from __future__ import annotations

import numpy as np

_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


def oriented_box_aabb(position, rotation, centre_offset, half_extents) -> np.ndarray:
    """(2, 3) [min, max] of a box given in a link frame (offset and half sizes in that frame)."""
    corners = (_SIGNS * np.asarray(half_extents)) + np.asarray(centre_offset)
    world = corners @ np.asarray(rotation).T + np.asarray(position)
    return np.stack([world.min(axis=0), world.max(axis=0)])


def box_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean gap between two AABBs, 0 when they overlap (the original's BoxDistance)."""
    gap = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.sqrt(np.dot(gap, gap)))
