"""The two discrete control laws, as pure joint-space arithmetic."""

import numpy as np
import pytest

from pixelreach.sim import decode_action, position_targets, velocity_targets

LOWER, UPPER = np.array([-0.75, -0.75]), np.array([2.0, 2.0])


@pytest.mark.parametrize(
    ("action", "joint", "sign"),
    [(0, 0, 1.0), (1, 0, -1.0), (2, 1, 1.0), (3, 1, -1.0), (4, 2, 1.0), (5, 2, -1.0)],
)
def test_decode_action(action, joint, sign):
    assert decode_action(action, 3) == (joint, sign)


@pytest.mark.parametrize("action", [-1, 4])
def test_decode_action_out_of_range(action):
    with pytest.raises(ValueError, match="action"):
        decode_action(action, 2)


def test_position_targets_nudge_one_joint():
    new = position_targets(np.array([0.0, 0.25]), 0, LOWER, UPPER, 0.15)
    np.testing.assert_allclose(new, [0.15, 0.25])
    new = position_targets(np.array([0.0, 0.25]), 3, LOWER, UPPER, 0.15)
    np.testing.assert_allclose(new, [0.0, 0.10])


def test_position_targets_clamp_to_limits_and_do_not_mutate():
    targets = np.array([1.95, -0.7])
    np.testing.assert_allclose(position_targets(targets, 0, LOWER, UPPER, 0.15), [2.0, -0.7])
    np.testing.assert_allclose(position_targets(targets, 3, LOWER, UPPER, 0.15), [1.95, -0.75])
    np.testing.assert_array_equal(targets, [1.95, -0.7])


def test_velocity_accumulates_by_delta_and_clamps_at_vmax():
    angles, vel = np.array([0.0, 0.25]), np.zeros(2)
    expected = [(0.1, 0.1), (0.2, 0.3), (0.2, 0.5), (0.2, 0.7)]  # (velocity, joint1 angle)
    for v, a in expected:
        angles, vel = velocity_targets(angles, vel, 0, LOWER, UPPER, 0.1, 0.2)
        assert vel[0] == pytest.approx(v)
        assert angles[0] == pytest.approx(a)
        assert angles[1] == 0.25 and vel[1] == 0.0
    # braking: -0.1 per step, through zero
    angles, vel = velocity_targets(angles, vel, 1, LOWER, UPPER, 0.1, 0.2)
    assert (vel[0], angles[0]) == pytest.approx((0.1, 0.8))
    angles, vel = velocity_targets(angles, vel, 1, LOWER, UPPER, 0.1, 0.2)
    assert (vel[0], angles[0]) == pytest.approx((0.0, 0.8))


def test_every_joint_moves_by_its_velocity():
    angles, vel = velocity_targets(
        np.array([0.0, 0.0]), np.array([0.2, -0.1]), 0, LOWER, UPPER, 0.1, 0.2
    )
    # joint1's velocity is already at vmax (0.2 + 0.1 -> 0.2); joint2 keeps -0.1
    np.testing.assert_allclose(vel, [0.2, -0.1])
    np.testing.assert_allclose(angles, [0.2, -0.1])


def test_a_joint_at_its_limit_stops():
    angles, vel = velocity_targets(
        np.array([1.9, 0.0]), np.array([0.2, 0.0]), 0, LOWER, UPPER, 0.1, 0.2
    )
    np.testing.assert_allclose(angles, [2.0, 0.0])  # 1.9 + 0.2 clamped to 2.0
    np.testing.assert_allclose(vel, [0.0, 0.0])  # and its velocity is gone
    angles, vel = velocity_targets(
        np.array([-0.7, 0.5]), np.array([-0.1, 0.1]), 1, LOWER, UPPER, 0.1, 0.2
    )
    np.testing.assert_allclose(angles, [-0.75, 0.6])
    np.testing.assert_allclose(vel, [0.0, 0.1])
