"""Frame conversion: uint8 RGB whatever form getCameraImage returns, and the network's view."""

import numpy as np

from pixelreach.camera import frame_strip, side_by_side, to_chw_float, to_rgb_uint8, upscale


def rgba(h=3, w=2):
    # pixel (r, c) = (10r + c, 100 + 10r + c, 200 + c, 255)
    r, c = np.mgrid[0:h, 0:w]
    return np.stack([10 * r + c, 100 + 10 * r + c, 200 + c, np.full_like(r, 255)], axis=-1)


def test_from_numpy_uint8():
    raw = rgba().astype(np.uint8)
    out = to_rgb_uint8(raw.reshape(-1), 2, 3)
    assert out.shape == (3, 2, 3) and out.dtype == np.uint8 and out.flags.c_contiguous
    np.testing.assert_array_equal(out[2, 1], [21, 121, 201])
    np.testing.assert_array_equal(out, raw[..., :3])


def test_from_flat_list_of_ints():
    raw = rgba()
    out = to_rgb_uint8(raw.reshape(-1).tolist(), 2, 3)
    assert out.dtype == np.uint8
    np.testing.assert_array_equal(out, raw[..., :3])


def test_returns_a_new_array():
    raw = rgba().astype(np.uint8)
    out = to_rgb_uint8(raw, 2, 3)
    out[:] = 0
    assert raw[..., :3].any()


def test_chw_float():
    frame = rgba().astype(np.uint8)[..., :3]
    chw = to_chw_float(frame)
    assert chw.shape == (3, 3, 2) and chw.dtype == np.float32
    assert chw[1, 2, 1] == np.float32(121 / 255)
    assert to_chw_float(frame, scale=False)[2, 0, 1] == 201.0


def test_upscale_and_strip():
    frame = rgba().astype(np.uint8)[..., :3]
    big = upscale(frame, 2)
    assert big.shape == (6, 4, 3)
    np.testing.assert_array_equal(big[5, 3], frame[2, 1])
    strip = frame_strip([frame, frame + 1, frame + 2], max_frames=2)
    assert strip.shape == (3, 4, 3)
    np.testing.assert_array_equal(strip[:, 2:], frame + 2)  # first and last frames kept


def test_two_stacked_cameras_show_side_by_side():
    side = rgba().astype(np.uint8)[..., :3]
    top = 255 - side
    stacked = np.concatenate([side, top], axis=-1)  # (3, 2, 6): the env's two-camera frame
    picture = side_by_side(stacked)
    assert picture.shape == (3, 4, 3)
    np.testing.assert_array_equal(picture[:, :2], side)
    np.testing.assert_array_equal(picture[:, 2:], top)
    assert side_by_side(side) is side  # one camera: unchanged
    strip = frame_strip([stacked, stacked], max_frames=2)
    assert strip.shape == (3, 8, 3)
    np.testing.assert_array_equal(strip[:, 6:], top)
