"""Raw renderer output to uint8 RGB frames, and the network's view of a frame."""

from __future__ import annotations

import cv2
import numpy as np


def to_rgb_uint8(raw, width: int, height: int) -> np.ndarray:
    """(H, W, 3) uint8 from getCameraImage's RGBA, whether it came as a numpy array or a flat list.

    A new array every call; OpenCV drops the alpha channel ~15x faster than a numpy slice copy.
    """
    arr = np.asarray(raw)
    if arr.dtype != np.uint8:
        arr = arr.astype(np.uint8)
    return cv2.cvtColor(np.ascontiguousarray(arr.reshape(height, width, 4)), cv2.COLOR_RGBA2RGB)


def to_chw_float(frame: np.ndarray, scale: bool = True) -> np.ndarray:
    """(3, H, W) float32, in [0, 1] when ``scale`` (the original fed 0-255)."""
    chw = np.transpose(frame, (2, 0, 1)).astype(np.float32)
    return chw / 255.0 if scale else chw
