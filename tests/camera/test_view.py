"""Camera maths against pybullet's own matrices and a pinhole worked out by hand."""

import math

import numpy as np
import pybullet
import pytest

from pixelreach.camera import (
    CameraSpec,
    carried,
    gl_list,
    project,
    projection_matrix,
    view_matrix,
)

SPECS = [
    CameraSpec(),
    CameraSpec(width=96, height=48, eye=(1.0, -2.0, 1.5), target=(0.2, 0.3, 0.4), fov=45.0),
    CameraSpec(
        width=32,
        height=80,
        eye=(-1.0, -3.0, 0.5),
        target=(0.5, 0.0, 0.85),
        fov=90.0,
        near=0.01,
        far=10.0,
    ),
]


@pytest.mark.parametrize("spec", SPECS)
def test_view_matrix_matches_pybullet(spec):
    expected = pybullet.computeViewMatrix(list(spec.eye), list(spec.target), list(spec.up))
    np.testing.assert_allclose(gl_list(view_matrix(spec)), expected, atol=1e-6)


@pytest.mark.parametrize("spec", SPECS)
def test_projection_matrix_matches_pybullet(spec):
    expected = pybullet.computeProjectionMatrixFOV(spec.fov, spec.aspect, spec.near, spec.far)
    np.testing.assert_allclose(gl_list(projection_matrix(spec)), expected, rtol=1e-6, atol=1e-6)


def test_default_camera_is_the_originals():
    spec = CameraSpec()
    assert (spec.width, spec.height, spec.fov) == (64, 64, 60.0)
    assert spec.eye == [0.5, -3.0, 0.85]
    # looking along +y
    forward = np.subtract(spec.target, spec.eye)
    np.testing.assert_allclose(forward / np.linalg.norm(forward), [0, 1, 0])


def test_project_by_hand():
    # The default camera sits 3 m in front of the y = 0 plane; f = 1 / tan(30 deg) = 1.732051,
    # 32 px per unit of normalised image. The tube centre (1.15, 0, 0.075) is 0.65 m right of
    # and 0.775 m below the image centre:
    #   column = 32 (1 + 1.732051 * 0.65 / 3)  = 44.0089
    #   row    = 32 (1 + 1.732051 * 0.775 / 3) = 46.3183   (row 0 at the top)
    np.testing.assert_allclose(
        project(CameraSpec(), [1.15, 0.0, 0.075]), [[44.0089, 46.3183]], atol=1e-4
    )
    # the look-at point is the image centre; a point above it has a smaller row
    np.testing.assert_allclose(
        project(CameraSpec(), [[0.5, 0.0, 0.85], [0.5, 0.0, 1.85]]),
        [[32.0, 32.0], [32.0, 32 * (1 - math.sqrt(3) / 3)]],
        atol=1e-9,
    )


@pytest.mark.parametrize("fov", [0.5, 0.0, 171.0, 200.0])
def test_fov_out_of_range(fov):
    with pytest.raises(ValueError, match=r"camera.fov=.* must be in \[1, 170\] degrees"):
        CameraSpec(fov=fov).validate()


def test_tiny_image_rejected():
    with pytest.raises(ValueError, match=r"camera.width=4 must be a whole number in \[8, 1024\]"):
        CameraSpec(width=4, height=64).validate()


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"eye": [1, 2]}, "eye"),
        ({"eye": [0.5, 0.0, 0.85]}, "target"),  # the eye on its own look-at point
        ({"target": [0.0, float("nan"), 0.0]}, "target"),
        ({"up": [0.0, 1.0, 0.0]}, "up"),  # along the view direction
        ({"width": 4096}, "width"),
        ({"near": 0.0}, "near"),
    ],
)
def test_impossible_cameras_are_refused_naming_the_key(kwargs, key):
    with pytest.raises(ValueError, match=rf"^env\.camera\.{key}="):
        CameraSpec(**kwargs).validate("env.camera.")


def test_a_carried_camera_turns_with_the_arms_heading():
    spec = CameraSpec(eye=[-0.2, 0.0, 0.5], target=[0.3, 0.0, -1.0], up=[1.0, 0.0, 0.0])
    spec.mount = "gripper"
    ahead = carried(spec, [1.0, 0.0, 0.4])  # heading 0: the offsets as given
    np.testing.assert_allclose(ahead.eye, [0.8, 0.0, 0.9])
    np.testing.assert_allclose(ahead.target, [1.3, 0.0, -0.6])
    assert ahead.mount == "world"
    left = carried(spec, [0.0, 2.0, 0.4])  # heading +90 degrees: +x offsets point along +y
    np.testing.assert_allclose(left.eye, [0.0, 1.8, 0.9], atol=1e-12)
    np.testing.assert_allclose(left.up, [0.0, 1.0, 0.0], atol=1e-12)


def test_an_unknown_mount_is_refused_naming_the_key():
    with pytest.raises(ValueError, match=r"^env\.camera2\.mount='hand' must be one of world, "):
        CameraSpec(mount="hand").validate("env.camera2.")
