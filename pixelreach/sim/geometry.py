"""Axis-aligned boxes: the original measured everything with link bounding boxes."""

from __future__ import annotations

import numpy as np


def oriented_box_aabb(position, rotation, centre_offset, half_extents) -> np.ndarray:
    """(2, 3) [min, max] of a box given in a link frame (offset and half sizes in that frame).

    The world half sizes of a rotated box's AABB are |R| @ half (the extreme corner per axis),
    the same as the min/max over its eight corners at a third of the cost: this runs on every
    contact substep.
    """
    rotation = np.asarray(rotation)
    centre = rotation @ np.asarray(centre_offset) + position
    half = np.abs(rotation) @ np.asarray(half_extents)
    return np.array([centre - half, centre + half])


def box_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean gap between two AABBs, 0 when they overlap (the original's BoxDistance)."""
    gap = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.sqrt(np.dot(gap, gap)))
