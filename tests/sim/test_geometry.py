"""box_distance and oriented_box_aabb against numbers worked out by hand."""

import math

import numpy as np
import pytest

from pixelreach.sim import box_distance, oriented_box_aabb
from pixelreach.sim.robots.udacity import MIDDLE_HALF, MIDDLE_OFFSET


def box(lo, hi):
    return np.array([lo, hi], dtype=float)


def test_box_distance_gap_along_one_axis():
    # x: [0, 1] and [3, 4] -> 2 m apart; y and z overlap
    assert box_distance(box([0, 0, 0], [1, 1, 1]), box([3, 0, 0], [4, 1, 1])) == 2.0


def test_box_distance_is_symmetric_and_diagonal():
    # gaps 0.3 in x, 0.4 in z (y overlaps): sqrt(0.09 + 0.16) = 0.5
    a, b = box([0, 0, 0], [1, 1, 1]), box([1.3, 0.5, 1.4], [2, 2, 2])
    assert box_distance(a, b) == pytest.approx(0.5, abs=1e-12)
    assert box_distance(b, a) == pytest.approx(0.5, abs=1e-12)
    # all three axes: gaps 1, 2, 2 -> 3
    assert box_distance(box([0, 0, 0], [1, 1, 1]), box([2, 3, -4], [4, 5, -2])) == pytest.approx(3)


def test_box_distance_zero_when_touching_or_overlapping():
    a = box([0, 0, 0], [1, 1, 1])
    assert box_distance(a, box([1, 0, 0], [2, 1, 1])) == 0.0  # faces touch
    assert box_distance(a, box([0.5, 0.5, 0.5], [3, 3, 3])) == 0.0  # overlap
    assert box_distance(a, box([0.2, 0.2, 0.2], [0.3, 0.3, 0.3])) == 0.0  # inside


def test_oriented_box_aabb_identity_rotation():
    # centre = position + offset = (1, 2, 3.5); half sizes (0.1, 0.2, 0.3)
    aabb = oriented_box_aabb([1, 2, 3], np.eye(3), [0, 0, 0.5], [0.1, 0.2, 0.3])
    np.testing.assert_allclose(aabb, [[0.9, 1.8, 3.2], [1.1, 2.2, 3.8]], atol=1e-12)


def test_oriented_box_aabb_quarter_turn_about_y():
    # R_y(90 deg) maps local z to world x and local x to world -z: the offset (0, 0, 1) lands at
    # x = +1, and the half sizes (0.1, 0.2, 0.3) become (0.3, 0.2, 0.1) in the world.
    c, s = math.cos(math.pi / 2), math.sin(math.pi / 2)
    rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    aabb = oriented_box_aabb([0, 0, 0], rot, [0, 0, 1], [0.1, 0.2, 0.3])
    np.testing.assert_allclose(aabb, [[0.7, -0.2, -0.1], [1.3, 0.2, 0.1]], atol=1e-12)


def test_oriented_box_aabb_45_degrees_about_z():
    # a 1 x 1 square turned 45 deg spans +-sqrt(2)/2 in x and y; z unchanged
    c = s = math.sqrt(0.5)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    aabb = oriented_box_aabb([0, 0, 0], rot, [0, 0, 0], [0.5, 0.5, 0.25])
    h = math.sqrt(2) / 2
    np.testing.assert_allclose(aabb, [[-h, -h, -0.25], [h, h, 0.25]], atol=1e-12)


def test_oriented_box_aabb_matches_its_corners():
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    pos, off, half = rng.normal(size=3), rng.normal(size=3), rng.uniform(0.1, 1, size=3)
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    corners = (signs * half + off) @ q.T + pos
    np.testing.assert_allclose(
        oriented_box_aabb(pos, q, off, half), [corners.min(axis=0), corners.max(axis=0)], atol=1e-12
    )


def test_gripper_middle_aabb_at_rest_by_hand():
    # rest pose: joint2 pivot at (0, 0, 1.01), arm tilted by joint1 + joint2 = 0.25 rad about y;
    # sin .25 = 0.247404, cos .25 = 0.968912.
    # centre = pivot + 0.76 (sin, 0, cos) = (0.188027, 0, 1.746373)
    # half x = 0.005 cos + 0.035 sin = 0.013504; half z = 0.005 sin + 0.035 cos = 0.035149
    a = 0.25
    rot = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    aabb = oriented_box_aabb([0, 0, 1.01], rot, MIDDLE_OFFSET, MIDDLE_HALF)
    np.testing.assert_allclose(
        aabb, [[0.174523, -0.005, 1.711224], [0.201531, 0.005, 1.781522]], atol=2e-6
    )
    # its gap to the tube's box [1.1, 1.2] x [-.05, .05] x [0, .15]:
    # dx = 1.1 - 0.201531 = 0.898469, dz = 1.711224 - 0.15 = 1.561224 -> sqrt(3.244667) = 1.801296
    tube = box([1.1, -0.05, 0.0], [1.2, 0.05, 0.15])
    assert box_distance(aabb, tube) == pytest.approx(1.801296, abs=2e-6)
