"""PixelReach-v0 end to end on the real pybullet env: API, determinism, isolation, outcomes,
control, info and argument checks."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils import seeding

import pixelreach  # noqa: F401  (registers PixelReach-v0)
from pixelreach.env import STEP_SECONDS
from pixelreach.sim.robots.udacity import ARM_LINKS

INFO_KEYS = {"outcome", "distance", "tip_pos", "tip_speed", "step", "reward_terms"}


def pose(*angles):
    return {"angles": np.array(angles, dtype=float)}


def play(env, actions, options=None):
    """Reset (optionally to a pose), then step ``actions`` until the episode ends."""
    env.reset(seed=0, options=options)
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return out


# -- Gymnasium API ----------------------------------------------------------------------------
@pytest.mark.parametrize("dof", [2, 3])
@pytest.mark.parametrize("control", ["position", "velocity"])
@pytest.mark.parametrize("objective", ["arm", "gripper"])
def test_check_env_passes_without_warnings(objective, control, dof, helpers):
    helpers.assert_check_env_clean(objective=objective, control=control, dof=dof)


def test_gym_make_passes_kwargs():
    env = gym.make("PixelReach-v0", objective="gripper", dof=3, max_steps=7)
    try:
        assert env.unwrapped.objective == "gripper"
        assert env.unwrapped.max_steps == 7
        assert env.action_space == gym.spaces.Discrete(6)
        obs, info = env.reset(seed=1)
        assert obs.shape == (64, 64, 3) and obs.dtype == np.uint8
        obs, reward, terminated, truncated, info = env.step(0)
        assert env.observation_space.contains(obs) and isinstance(reward, float)
    finally:
        env.close()


def test_close_twice_is_safe(make_env):
    env = make_env()
    env.reset(seed=0)
    env.close()
    env.close()
    assert not env.sim.connected
    made = gym.make("PixelReach-v0")
    made.close()
    made.close()


# -- determinism and isolation ------------------------------------------------------------------
def test_same_seed_same_rollout(make_env, helpers):
    a = helpers.rollout(make_env(), seed=3, steps=50)
    b = helpers.rollout(make_env(), seed=3, steps=50)
    frames_a, rewards_a, flags_a, infos_a = a
    frames_b, rewards_b, flags_b, infos_b = b
    assert len(frames_a) == len(frames_b)
    for fa, fb in zip(frames_a, frames_b, strict=True):
        np.testing.assert_array_equal(fa, fb)
    assert rewards_a == rewards_b and flags_a == flags_b
    helpers.assert_infos_equal(infos_a, infos_b)
    # and the rollout did something: the arm moved and the frames differ
    assert any(not np.array_equal(frames_a[0], f) for f in frames_a[1:])
    assert len({round(i["distance"], 9) for i in infos_a}) > 5


def test_reset_with_same_seed_repeats_in_one_env(make_env, helpers):
    env = make_env(target_randomize=True)
    first = helpers.rollout(env, seed=11, steps=20)
    second = helpers.rollout(env, seed=11, steps=20)
    assert first[1] == second[1]
    helpers.assert_infos_equal(first[3], second[3])


def test_randomized_tube_follows_the_seed(make_env):
    env = make_env(target_randomize=True)
    xs = {}
    for seed in (0, 1, 2, 0):
        _, info = env.reset(seed=seed)
        x = info["target_x"]
        # drawn from env.np_random, which Gymnasium seeds with the reset seed
        rng, _ = seeding.np_random(seed)
        assert x == rng.uniform(0.9, 1.3)
        assert 0.9 <= x <= 1.3
        np.testing.assert_allclose(env.sim.body_position(env.world.tube), [x, 0.0, 0.075])
        assert xs.setdefault(seed, x) == x  # seed 0 twice -> the same x
    assert len(set(xs.values())) == 3  # different seeds -> different x
    # without a seed, the next episode draws the next number of the same stream
    _, info = env.reset()
    rng, _ = seeding.np_random(0)
    rng.uniform(0.9, 1.3)
    assert info["target_x"] == rng.uniform(0.9, 1.3)


def test_fixed_tube_without_randomize(make_env):
    env = make_env()
    for seed in (0, 1):
        _, info = env.reset(seed=seed)
        assert info["target_x"] == 1.15


def test_two_envs_do_not_disturb_each_other(make_env, snapshot, helpers):
    a, b = make_env(), make_env()
    a.reset(seed=0)
    b.reset(seed=0, options={"target_x": 0.95})
    b.step(2)
    before = snapshot(b)
    frame_a0 = snapshot(a)["frame"]
    for action in (0, 0, 2, 2):
        a.step(action)
    a.reset(seed=5, options={"target_x": 1.3})
    a.step(0)
    assert not np.array_equal(snapshot(a)["frame"], frame_a0)
    helpers.assert_snapshots_equal(before, snapshot(b))


def test_interleaved_rollouts_equal_separate_ones(make_env, helpers):
    separate = [helpers.rollout(make_env(), seed=s, steps=30) for s in (1, 2)]
    envs = [make_env(), make_env()]
    rngs = [np.random.default_rng(s) for s in (1, 2)]
    logs = [
        ([o], [], [], [i])
        for o, i in (env.reset(seed=s) for env, s in zip(envs, (1, 2), strict=True))
    ]
    for _ in range(30):
        for env, rng, log in zip(envs, rngs, logs, strict=True):
            obs, reward, term, trunc, info = env.step(int(rng.integers(env.action_space.n)))
            log[0].append(obs)
            log[1].append(reward)
            log[2].append((term, trunc))
            log[3].append(info)
            if term or trunc:
                obs, info = env.reset()
                log[0].append(obs)
                log[3].append(info)
    for (frames, rewards, flags, infos), (f2, r2, fl2, i2) in zip(separate, logs, strict=True):
        assert rewards == r2 and flags == fl2
        for x, y in zip(frames, f2, strict=True):
            np.testing.assert_array_equal(x, y)
        helpers.assert_infos_equal(infos, i2)


# -- outcomes -----------------------------------------------------------------------------------
def test_arm_win_from_rest_in_eleven_steps(make_env):
    env = make_env(objective="arm")
    steps = play(env, [0] * 20)  # joint1 + until something happens
    assert len(steps) == 11
    assert all(not t and not tr and i["outcome"] is None for _, t, tr, i in steps[:-1])
    reward, terminated, truncated, info = steps[-1]
    assert info["outcome"] == "win" and info["step"] == 11
    assert terminated and not truncated
    assert reward == pytest.approx(10 * (1 + (1 - 11 / 100)))  # 18.9
    assert env.world.touch().links == {"link2"}


def test_arm_win_in_one_step_from_a_pose(make_env):
    env = make_env(objective="arm")
    [(reward, terminated, truncated, info)] = play(env, [0], pose(1.5, 0.25))
    assert (info["outcome"], terminated, truncated) == ("win", True, False)
    assert reward == pytest.approx(10 * (1 + (1 - 1 / 100)))  # 19.9
    assert env.world.touch().links == {"link2"}
    np.testing.assert_allclose(info["angles"], [1.575, 0.25])  # stopped at the contact substep


def test_arm_win_through_gripper_middle_has_zero_distance(make_env):
    env = make_env(objective="arm")
    [(reward, terminated, truncated, info)] = play(env, [2], pose(1.0, 1.2))
    assert (info["outcome"], terminated, truncated) == ("win", True, False)
    assert env.world.touch().links == {"gripper_middle"}
    assert info["distance"] == 0.0


def test_gripper_win_only_through_the_gripper_base(make_env):
    env = make_env(objective="gripper")
    [(reward, terminated, truncated, info)] = play(env, [0], pose(1.2, 0.85))
    assert (info["outcome"], terminated, truncated) == ("win", True, False)
    assert env.world.touch().links == {"gripperbase"}
    assert reward == pytest.approx(19.9)


@pytest.mark.parametrize(
    ("start", "action", "link"), [((1.5, 0.25), 0, "link2"), ((1.0, 1.2), 2, "gripper_middle")]
)
def test_gripper_wrong_contact_through_other_links(make_env, start, action, link):
    # the same moves win for objective=arm (tests above)
    env = make_env(objective="gripper")
    [(reward, terminated, truncated, info)] = play(env, [action], pose(*start))
    assert (info["outcome"], terminated, truncated) == ("wrong_contact", True, False)
    assert env.world.touch().links == {link}
    assert reward == -10.0


def test_gripper_wrong_contact_ignored_when_configured(make_env):
    # (1.3, 0.55) + joint1 ends with link2 in the tube: a loss by default...
    [(reward, terminated, _, info)] = play(make_env(objective="gripper"), [0], pose(1.3, 0.55))
    assert (info["outcome"], terminated, reward) == ("wrong_contact", True, -10.0)
    # ...and nothing at all when wrong contacts are ignored
    env = make_env(objective="gripper", wrong_contact="ignore")
    [(reward, terminated, truncated, info)] = play(env, [0], pose(1.3, 0.55))
    assert info["outcome"] is None and not terminated and not truncated
    assert env.world.touch().links == {"link2"}
    np.testing.assert_allclose(info["angles"], [1.45, 0.55])


def test_ground_from_rest(make_env):
    env = make_env(objective="arm")
    # joint2 + 12 times (0.25 -> 2.0, its limit), then joint1 + until the gripper hits the ground
    steps = play(env, [2] * 12 + [0] * 10)
    assert len(steps) == 18
    reward, terminated, truncated, info = steps[-1]
    assert (info["outcome"], terminated, truncated) == ("ground", True, False)
    assert reward == -10.0
    assert env.arm.middle_aabb()[0, 2] <= 0.05  # gripper_middle's lowest point
    assert not env.world.touch().links  # the tube was not touched


def test_ground_from_a_pose(make_env):
    env = make_env(objective="gripper")
    steps = play(env, [2, 2], pose(0.8, 1.7))
    assert [i["outcome"] for *_, i in steps] == [None, "ground"]
    assert steps[-1][1:3] == (True, False)


@pytest.mark.parametrize("max_steps", [100, 5])
def test_timeout_after_max_steps(make_env, max_steps):
    env = make_env(max_steps=max_steps)
    steps = play(env, [0, 1] * 60)  # joint1 back and forth: never touches anything
    assert len(steps) == max_steps
    assert all(not t and not tr for _, t, tr, _ in steps[:-1])
    reward, terminated, truncated, info = steps[-1]
    assert (info["outcome"], terminated, truncated) == ("timeout", False, True)
    assert info["step"] == max_steps
    assert reward == -20.0


def test_win_on_the_last_step_is_a_win_not_a_timeout(make_env):
    env = make_env(max_steps=11)
    steps = play(env, [0] * 11)
    reward, terminated, truncated, info = steps[-1]
    assert (info["outcome"], terminated, truncated) == ("win", True, False)
    assert reward == pytest.approx(10 * (1 + (1 - 11 / 11)))  # 10


# -- control and dof ----------------------------------------------------------------------------
def test_position_control_steps_and_clamps(make_env):
    env = make_env()
    env.reset(seed=0, options=pose(0.0, 1.85))
    _, _, _, _, info = env.step(2)
    np.testing.assert_allclose(info["angles"], [0.0, 2.0])
    _, _, _, _, info = env.step(2)  # at the limit: stays
    np.testing.assert_allclose(info["angles"], [0.0, 2.0])
    _, _, _, _, info = env.step(3)
    np.testing.assert_allclose(info["angles"], [0.0, 1.85])


def test_velocity_control_accumulates_and_clamps(make_env):
    env = make_env(control="velocity")
    env.reset(seed=0)
    # joint1: velocity 0.1, 0.2, 0.2 (clamped) -> angle 0.1, 0.3, 0.5; then -0.1 -> 0.1 -> 0.6
    expected = [(0, 0.1), (0, 0.3), (0, 0.5), (1, 0.6), (1, 0.6), (1, 0.5)]
    for action, angle in expected:
        _, _, terminated, _, info = env.step(action)
        assert not terminated
        np.testing.assert_allclose(info["angles"], [angle, 0.25], atol=1e-12)


def test_velocity_control_stops_at_a_limit(make_env):
    env = make_env(control="velocity")
    env.reset(seed=0, options=pose(0.0, 1.85))
    _, _, _, _, info = env.step(2)  # v = 0.1 -> 1.95
    np.testing.assert_allclose(info["angles"], [0.0, 1.95])
    _, _, _, _, info = env.step(2)  # v = 0.2 -> 2.15, clamped to 2.0, and v is dropped
    np.testing.assert_allclose(info["angles"], [0.0, 2.0])
    _, _, _, _, info = env.step(3)  # v = 0 - 0.1 (had v been kept, 0.2 - 0.1 would push on)
    np.testing.assert_allclose(info["angles"], [0.0, 1.9])


def test_dof2_has_four_actions_and_a_locked_base(make_env):
    env = make_env(dof=2)
    assert env.action_space == gym.spaces.Discrete(4)
    env.reset(seed=0)
    for a in range(4):
        _, _, _, _, info = env.step(a)
        assert info["angles"].shape == (2,)
    base = env.arm.link_index["base"]
    angles, _ = env.sim.joint_states(env.arm.body, [base])
    assert angles[0] == 0.0
    assert info["tip_pos"][1] == pytest.approx(0.0, abs=1e-12)


def test_dof3_has_six_actions_and_the_base_turns(make_env):
    env = make_env(dof=3)
    assert env.action_space == gym.spaces.Discrete(6)
    _, info = env.reset(seed=0)
    np.testing.assert_allclose(info["angles"], [0.0, 0.0, 0.25])
    _, _, _, _, info = env.step(0)  # joint 0 // 2 = the base: + 0.15 rad about z
    np.testing.assert_allclose(info["angles"], [0.15, 0.0, 0.25])
    # the rest tip (0.196686, 0, 1.780285) turned by 0.15 rad about z:
    # (x cos .15, x sin .15, z) = (0.194477, 0.029392, 1.780285)
    np.testing.assert_allclose(info["tip_pos"], [0.194477, 0.029392, 1.780285], atol=2e-6)
    for _ in range(6):
        _, _, _, _, info = env.step(0)
    assert info["angles"][0] == pytest.approx(0.75)  # the base's limit
    _, _, _, _, info = env.step(1)
    assert info["angles"][0] == pytest.approx(0.6)
    base = env.arm.link_index["base"]
    assert env.sim.joint_states(env.arm.body, [base])[0][0] == pytest.approx(0.6)
    _, _, _, _, info = env.step(4)  # actions 2..5 move joint1 and joint2 as with dof=2
    np.testing.assert_allclose(info["angles"], [0.6, 0.0, 0.4])


# -- info ---------------------------------------------------------------------------------------
def check_info(info, step):
    assert info.keys() >= INFO_KEYS
    assert info["step"] == step
    assert info["distance"] >= 0.0
    assert np.shape(info["tip_pos"]) == (3,)
    assert info["tip_speed"] >= 0.0
    assert isinstance(info["reward_terms"], dict)


def test_info_on_reset_and_every_step(make_env):
    env = make_env()
    rng = np.random.default_rng(0)
    _, info = env.reset(seed=0)
    check_info(info, 0)
    assert info["outcome"] is None and info["tip_speed"] == 0.0 and info["reward_terms"] == {}
    assert info["distance"] == pytest.approx(1.801296, abs=2e-6)  # see tests/sim/test_geometry
    np.testing.assert_allclose(info["tip_pos"], [0.196686, 0.0, 1.780285], atol=2e-6)
    prev = info
    for _ in range(40):
        _, _, terminated, truncated, info = env.step(int(rng.integers(4)))
        check_info(info, prev["step"] + 1)
        moved = np.linalg.norm(info["tip_pos"] - prev["tip_pos"])
        assert info["tip_speed"] == pytest.approx(moved / STEP_SECONDS)
        assert info["tip_speed"] == pytest.approx(moved / 0.1)
        np.testing.assert_allclose(info["tip_pos"], env.arm.tip())
        assert (info["outcome"] is not None) == (terminated or truncated)
        prev = info
        if terminated or truncated:
            _, prev = env.reset()
            check_info(prev, 0)


def test_tip_speed_of_one_joint1_step(make_env):
    env = make_env()
    _, info0 = env.reset(seed=0)
    _, _, _, _, info1 = env.step(0)
    # joint1 (z = 0.30) turns the rigid arm by 0.15 rad: the tip, r from the pivot, moves along
    # a chord of 2 r sin(0.075) (pybullet's link poses are float32, hence rel 1e-6)
    chord = np.linalg.norm(info1["tip_pos"] - info0["tip_pos"])
    radius = np.linalg.norm(info0["tip_pos"] - [0.0, 0.0, 0.30])
    assert chord == pytest.approx(2 * radius * np.sin(0.075), rel=1e-6)
    assert info1["tip_speed"] == pytest.approx(chord * 10)


def test_returned_infos_and_frames_are_not_shared(make_env):
    env = make_env()
    obs0, info0 = env.reset(seed=0)
    tip0 = info0["tip_pos"].copy()
    obs1, _, _, _, info1 = env.step(0)
    np.testing.assert_array_equal(info0["tip_pos"], tip0)
    assert obs0 is not obs1 and info0["tip_pos"] is not info1["tip_pos"]


# -- argument checks ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"objective": "bogus"}, "objective"),
        ({"max_steps": 0}, "max_steps"),
        ({"max_steps": 2.5}, "max_steps"),
        ({"reward": "bogus"}, "reward"),
        ({"control": "bogus"}, "control"),
        ({"dof": 5}, "dof"),
        ({"dof": 1}, "dof"),
        ({"camera": {"fov": 200.0}}, "fov"),
        ({"camera": {"fov": 0.0}}, "fov"),
        ({"render_mode": "bogus"}, "render_mode"),
        ({"wrong_contact": "bogus"}, "wrong_contact"),
        ({"win_links": ("nose",)}, "win_links"),
        ({"reward_alpha": 1.5}, "alpha"),
        ({"target_x_range": (1.3, 0.9)}, "target_x_range"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(kwargs, name):
    with pytest.raises(ValueError, match=name):
        env = pixelreach.env.PixelReachEnv(**kwargs)
        env.close()


def test_win_links_default_per_objective(make_env):
    assert make_env(objective="arm").win_links == frozenset(ARM_LINKS)
    assert make_env(objective="gripper").win_links == frozenset({"gripperbase"})
