"""What the env's camera shows: the arm moving, the teal tube where the maths says, no physics."""

import dataclasses

import numpy as np
import pytest

from docsgen.tube_pixels import FIELD
from docsgen.tube_pixels import WRIST as WRIST_CAMERA
from pixelreach.camera import carried, project

TUBE_RGB = np.array([0.01, 0.5, 0.5]) * 255  # (2.55, 127.5, 127.5) before shading


def teal(frame: np.ndarray) -> np.ndarray:
    """Pixels of the tube's colour under any shading: no red, green = blue, clearly lit."""
    f = frame.astype(int)
    r, g, b = f[..., 0], f[..., 1], f[..., 2]
    return (r <= 0.1 * g + 5) & (g >= 40) & (np.abs(g - b) <= 0.05 * g + 2)


def tube_pixel(env) -> np.ndarray:
    return project(env.camera.spec, [env.world.tube_x, 0.0, env.world.spec.length / 2])[0]


def near(mask: np.ndarray, col_row, radius: float) -> tuple[int, int]:
    """(teal pixels within ``radius`` of col_row, teal pixels farther away)."""
    rows, cols = np.nonzero(mask)
    d = np.hypot(cols + 0.5 - col_row[0], rows + 0.5 - col_row[1])
    return int((d <= radius).sum()), int((d > radius).sum())


def test_observation_shape_and_dtype(make_env):
    env = make_env()
    obs, _ = env.reset(seed=0)
    assert obs.shape == (64, 64, 3) and obs.dtype == np.uint8
    assert env.observation_space.contains(obs)


def test_frame_changes_when_the_arm_moves(make_env):
    env = make_env()
    obs0, _ = env.reset(seed=0)
    obs1, *_ = env.step(0)  # joint1 + 0.15 rad
    changed = np.any(obs0 != obs1, axis=-1)
    assert changed.sum() >= 10
    # ...in the upper half, where the arm is, not on the ground in front of the tube
    assert changed[:32].sum() > changed[40:].sum()
    obs2, *_ = env.step(1)  # back to the reset pose: the same picture again
    np.testing.assert_array_equal(obs2, obs0)


def test_rendering_does_not_step_physics(make_env, snapshot, helpers):
    env = make_env(render_mode="rgb_array")
    env.reset(seed=0)
    env.step(0)
    before = snapshot(env)
    big1, big2 = env.render(), env.render()
    assert big1.shape == (256, 256, 3) and big1.dtype == np.uint8
    np.testing.assert_array_equal(big1, big2)
    after = snapshot(env)
    helpers.assert_snapshots_equal(before, after)
    np.testing.assert_array_equal(after["velocities"], 0.0)


def test_observation_is_the_state_after_the_step(make_env, snapshot):
    env = make_env()
    env.reset(seed=0)
    obs, *_ = env.step(2)
    np.testing.assert_array_equal(obs, snapshot(env)["frame"])


def test_render_mode_none_returns_none(make_env):
    env = make_env()
    env.reset(seed=0)
    assert env.render() is None


def test_tube_is_teal_where_project_says(make_env):
    env = make_env()
    obs, _ = env.reset(seed=0)
    mask = teal(obs)
    centre = tube_pixel(env)  # (44.0, 46.3) for the default camera and tube
    inside, outside = near(mask, centre, radius=3.0)
    assert inside >= 2, "no teal pixels at the projected tube centre"
    assert outside == 0, "teal pixels far from the tube"
    col, row = int(centre[0]), int(centre[1])
    pixel = obs[row, col].astype(float)
    # shaded teal: a fraction (0.3..1.1) of the base colour, same hue
    scale = pixel[1] / TUBE_RGB[1]
    assert 0.3 <= scale <= 1.1
    np.testing.assert_allclose(pixel, TUBE_RGB * scale, atol=6)


@pytest.mark.parametrize("x", [0.9, 1.3])
def test_moving_the_tube_moves_its_pixels(make_env, x):
    env = make_env()
    obs_a, _ = env.reset(seed=0)
    old = tube_pixel(env)
    obs_b, info = env.reset(seed=0, options={"target_x": x})
    assert info["target_x"] == x
    new = tube_pixel(env)
    assert abs(new[0] - old[0]) > 2.5  # 0.25 / 0.15 m -> 4.6 / 2.8 px: it really moved
    inside, outside = near(teal(obs_b), new, 3.0)
    assert inside >= 2 and outside == 0
    assert near(teal(obs_b), old, 1.5)[0] == 0  # nothing teal left where it stood
    col, row = int(old[0]), int(old[1])
    assert not np.array_equal(obs_a[row, col], obs_b[row, col])
    # the rest of the picture (the arm, the sky) is unchanged
    np.testing.assert_array_equal(obs_a[:40], obs_b[:40])


# -- the second (top-down) camera ---------------------------------------------------------------
TOP = {"camera2": {}, "target_placement": "annulus", "dof": 3, "base_limit": 1.6}


@pytest.mark.parametrize(("radius", "angle"), [(0.9, 0.0), (1.3, 0.7), (1.1, -1.5), (1.3, 1.5)])
def test_second_camera_shows_the_tube_where_project_says(make_env, radius, angle):
    env = make_env(**TOP, target_angle_range=[-1.5, 1.5])
    obs, info = env.reset(seed=0, options={"target_radius": radius, "target_angle": angle})
    assert obs.shape == (64, 64, 6) and env.observation_space.contains(obs)
    x, y, _ = info["target"]
    top = project(env.camera2.spec, [x, y, env.world.spec.length])[0]  # the tube's top face
    inside, outside = near(teal(obs[..., 3:]), top, radius=2.5)
    assert inside >= 2 and outside == 0
    # the bearing shows: +x is up the image, +y to its left
    assert np.sign(round(32 - top[0], 6)) == np.sign(round(y, 6))


def test_sim_gap_moves_both_cameras(make_env):
    clean = make_env(**TOP)
    gapped = make_env(**TOP, sim_gap="harsh")
    a, _ = clean.reset(seed=0)
    b, _ = gapped.reset(seed=0)
    assert gapped.camera2.view != clean.camera2.view and gapped.camera.view != clean.camera.view
    for channels in (slice(0, 3), slice(3, 6)):
        assert np.any(a[..., channels] != b[..., channels])


# -- a camera carried on the wrist ----------------------------------------------------------------
WRIST = {**FIELD, "camera2": WRIST_CAMERA}  # the 2-D field seen as cameras=side_wrist sets it


def wrist_pose(env):
    return carried(env.camera2.spec, env.task.reach_point())


@pytest.mark.parametrize("angles", [None, [0.6, 0.3, 0.4], [-0.9, 0.5, 0.2]])
def test_a_wrist_camera_follows_the_gripper(make_env, angles):
    env = make_env(**WRIST)
    obs, _ = env.reset(seed=0, options={"angles": angles})
    grip = env.task.reach_point()
    np.testing.assert_allclose(project(wrist_pose(env), grip)[0], [32, 32], atol=1e-6)
    x, y, _ = grip  # image up is the arm's heading: a point farther out along it is up the image
    ahead = project(wrist_pose(env), [1.2 * x, 1.2 * y, grip[2] - 0.5])[0]
    assert ahead[1] < 32 and abs(ahead[0] - 32) < 1e-6
    # and it is what renders: the same frame as a fixed camera put at that pose by hand
    field = {k: v for k, v in WRIST.items() if k != "camera2"}
    fixed = make_env(camera2=dataclasses.asdict(wrist_pose(env)), **field)
    fixed.reset(seed=0, options={"angles": angles})
    np.testing.assert_array_equal(env.camera2.frame(), fixed.camera2.frame())


def test_a_wrist_camera_frame_moves_with_the_arm_and_the_tube_where_project_says(make_env):
    env = make_env(**WRIST)
    options = {"target_radius": 1.1, "target_angle": 0.5}
    rest, _ = env.reset(seed=0, options=options)
    tube_top = [env.world.tube_x, env.world.tube_y, env.world.spec.length]
    top = project(wrist_pose(env), tube_top)[0]
    inside, outside = near(teal(rest[..., 3:]), top, radius=2.5)
    assert inside >= 2 and outside == 0
    moved, _ = env.reset(seed=0, options={**options, "angles": [0.5, 0.3, 0.3]})
    assert np.any(rest[..., 3:] != moved[..., 3:])  # the wrist view moved with the arm
