"""Episode videos and frame strips.

Videos are H.264 in yuv420p (what browsers and TensorBoard's neighbours play) through PyAV, with
frames padded to even sizes as yuv420p needs; without PyAV, OpenCV writes MPEG-4 Part 2 (mp4v),
which desktop players show but most browsers do not."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import cv2
import numpy as np


def side_by_side(frame: np.ndarray) -> np.ndarray:
    """An observation of k cameras stacked as channels (H, W, 3k) as one picture (H, k*W, 3):
    the second camera's view beside the first, which an image viewer and an mp4 can show."""
    if frame.shape[-1] == 3:
        return frame
    return np.concatenate(np.split(frame, frame.shape[-1] // 3, axis=-1), axis=1)


def upscale(frame: np.ndarray, factor: int) -> np.ndarray:
    """Nearest-neighbour enlargement so 64x64 frames stay crisp in a viewer."""
    return np.repeat(np.repeat(frame, factor, axis=0), factor, axis=1)


def frame_strip(frames: list[np.ndarray], max_frames: int = 12) -> np.ndarray:
    """Evenly spaced frames side by side, (H, k*W, 3) uint8 (each frame side_by_side)."""
    if not frames:
        raise ValueError("frame_strip needs at least one frame")
    idx = np.linspace(0, len(frames) - 1, min(max_frames, len(frames))).round().astype(int)
    return np.concatenate([side_by_side(frames[i]) for i in idx], axis=1)


def write_mp4(
    frames: list[np.ndarray], path: str | Path, fps: float = 10.0, scale: int = 4
) -> Path:
    """Write RGB frames (or stacked cameras, side_by_side) to an mp4 at ``path`` (callers that
    need it atomic pass a temp path)."""
    if not frames:
        raise ValueError("write_mp4 needs at least one frame")
    path = Path(path)
    frames = [even(upscale(side_by_side(f), scale)) for f in frames]
    try:
        import av
    except ImportError:
        return _write_opencv(frames, path, fps)
    with av.open(str(path), mode="w", format="mp4") as container:
        stream = container.add_stream("libx264", rate=Fraction(fps).limit_denominator(1000))
        stream.height, stream.width = frames[0].shape[:2]
        stream.pix_fmt = "yuv420p"
        for f in frames:
            container.mux(stream.encode(av.VideoFrame.from_ndarray(f, format="rgb24")))
        container.mux(stream.encode())  # flush the encoder's delayed frames
    return path


def even(frame: np.ndarray) -> np.ndarray:
    """Pad an odd height or width by one edge row or column (yuv420p halves both)."""
    h, w = frame.shape[:2]
    return np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")


def _write_opencv(frames: list[np.ndarray], path: Path, fps: float) -> Path:
    h, w = frames[0].shape[:2]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    if not writer.isOpened():
        raise RuntimeError(f"OpenCV could not open a video writer for {path}")
    try:
        for f in frames:
            writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
    finally:
        writer.release()
    return path


def write_png(frame: np.ndarray, path: str | Path, scale: int = 1) -> Path:
    path = Path(path)
    if not cv2.imwrite(str(path), cv2.cvtColor(upscale(frame, scale), cv2.COLOR_RGB2BGR)):
        raise RuntimeError(f"OpenCV could not write {path}")
    return path
