"""The side camera: view maths, frame conversion, videos. Imports nothing else of pixelreach."""

from pixelreach.camera.frames import to_chw_float, to_rgb_uint8
from pixelreach.camera.noise import perturb_frame
from pixelreach.camera.video import frame_strip, side_by_side, upscale, write_mp4, write_png
from pixelreach.camera.view import (
    CameraSpec,
    TopCameraSpec,
    carried,
    gl_list,
    project,
    projection_matrix,
    view_matrix,
)

__all__ = [
    "CameraSpec",
    "TopCameraSpec",
    "carried",
    "gl_list",
    "project",
    "projection_matrix",
    "view_matrix",
    "perturb_frame",
    "to_chw_float",
    "to_rgb_uint8",
    "frame_strip",
    "side_by_side",
    "upscale",
    "write_mp4",
    "write_png",
]
