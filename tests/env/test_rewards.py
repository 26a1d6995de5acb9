"""Every reward formula against numbers written out by hand, then the env against the formulas."""

import math

import numpy as np
import pytest

from pixelreach.env.rewards import (
    TABLE1,
    Reward,
    exponential_reward,
    low_pass,
    win_reward,
)

K = 10.0


# -- the formulas -------------------------------------------------------------------------------
def test_win_reward():
    assert win_reward(K, 1, 100) == pytest.approx(19.9)  # 10 (1 + 0.99)
    assert win_reward(K, 30, 100) == pytest.approx(17.0)  # 10 (1 + 0.70)
    assert win_reward(K, 100, 100) == pytest.approx(10.0)  # 10 (1 + 0)
    assert win_reward(5.0, 10, 40) == pytest.approx(8.75)  # 5 (1 + 0.75)


def test_low_pass():
    assert low_pass(0.0, 0.1, 0.8) == pytest.approx(0.02)  # 0.8*0 + 0.2*0.1
    assert low_pass(0.02, 0.05, 0.8) == pytest.approx(0.026)  # 0.016 + 0.010
    assert low_pass(0.04, 0.05, 0.6) == pytest.approx(0.044)  # 0.024 + 0.020
    assert low_pass(0.3, -1.0, 1.0) == pytest.approx(0.3)  # alpha 1 ignores the new delta
    assert low_pass(0.3, -1.0, 0.0) == pytest.approx(-1.0)  # alpha 0 is the raw delta


def test_exponential_reward():
    # 1 * (1 - exp(-4 * 0.02) - 0.2) = 0.8 - 0.923116 = -0.123116
    assert exponential_reward(0.02, -4.0, 1.0, 0.2) == pytest.approx(-0.12311634638663577)
    # standing still costs beta * epsilon
    assert exponential_reward(0.0, -4.0, 1.0, 0.2) == pytest.approx(-0.2)
    assert exponential_reward(0.0, -4.0, 4.0, 0.2) == pytest.approx(-0.8)
    # saturates at beta (1 - epsilon) for fast approach
    assert exponential_reward(10.0, -4.0, 4.0, 0.2) == pytest.approx(3.2, abs=1e-12)


def test_table1_presets():
    assert TABLE1["arm"] == {"alpha": 0.8, "epsilon": 0.2, "alpha1": -4.0, "beta": 1.0}
    assert TABLE1["gripper"] == {"alpha": 0.6, "epsilon": 0.2, "alpha1": -4.0, "beta": 4.0}


@pytest.mark.parametrize(("objective", "alpha", "beta"), [("arm", 0.8, 1.0), ("gripper", 0.6, 4.0)])
def test_env_uses_table1_per_objective(make_env, objective, alpha, beta):
    fn = make_env(objective=objective).reward_fn
    assert (fn.mode, fn.k, fn.max_steps) == ("report", 10.0, 100)
    assert (fn.alpha, fn.epsilon, fn.alpha1, fn.beta) == (alpha, 0.2, -4.0, beta)


def test_env_overrides_table1(make_env):
    fn = make_env(
        objective="gripper",
        reward_alpha=0.5,
        reward_epsilon=0.1,
        reward_alpha1=-2.0,
        reward_beta=2.0,
        reward_k=5.0,
        max_steps=40,
    ).reward_fn
    assert (fn.alpha, fn.epsilon, fn.alpha1, fn.beta, fn.k, fn.max_steps) == (
        0.5,
        0.1,
        -2.0,
        2.0,
        5.0,
        40,
    )


# -- report mode over a hand-made episode ---------------------------------------------------------
def test_report_arm_distance_sequence():
    r = Reward(mode="report", **TABLE1["arm"])
    r.reset(1.0)  # the reset distance: step 1 already has a delta
    # d: 1.0 -> 0.9   delta 0.1    avg = 0.8*0     + 0.2*0.1  = 0.02
    reward, terms = r(None, 0.9, 1)
    assert r.avg_delta == pytest.approx(0.02)
    assert reward == pytest.approx(1 - math.exp(-4 * 0.02) - 0.2)
    assert reward == pytest.approx(-0.12311634638663577)
    assert terms == {"progress": reward}
    # d: 0.9 -> 0.85  delta 0.05   avg = 0.8*0.02  + 0.2*0.05 = 0.026
    reward, _ = r(None, 0.85, 2)
    assert r.avg_delta == pytest.approx(0.026)
    assert reward == pytest.approx(-0.10122529742120484)  # 0.8 - exp(-0.104)
    # d: 0.85 -> 0.85 delta 0      avg = 0.8*0.026 + 0         = 0.0208
    reward, _ = r(None, 0.85, 3)
    assert r.avg_delta == pytest.approx(0.0208)
    assert reward == pytest.approx(-0.12016709539647658)  # 0.8 - exp(-0.0832)
    # d: 0.85 -> 0.95 delta -0.1   avg = 0.8*0.0208 - 0.2*0.1 = -0.00336
    reward, _ = r(None, 0.95, 4)
    assert r.avg_delta == pytest.approx(-0.00336)
    assert reward == pytest.approx(-0.21353072278244728)  # 0.8 - exp(0.01344)
    # a win at step 5: 10 (1 + (1 - 5/100)) = 19.5, whatever the distance
    reward, terms = r("win", 0.3, 5)
    assert reward == pytest.approx(19.5) and terms == {"win": reward}


def test_report_gripper_distance_sequence():
    r = Reward(mode="report", **TABLE1["gripper"])
    r.reset(1.0)
    # d: 1.0 -> 0.9   avg = 0.6*0    + 0.4*0.1  = 0.04   r = 4 (0.8 - exp(-0.16))
    reward, _ = r(None, 0.9, 1)
    assert r.avg_delta == pytest.approx(0.04)
    assert reward == pytest.approx(-0.20857515586484543)
    # d: 0.9 -> 0.85  avg = 0.6*0.04 + 0.4*0.05 = 0.044  r = 4 (0.8 - exp(-0.176))
    reward, _ = r(None, 0.85, 2)
    assert r.avg_delta == pytest.approx(0.044)
    assert reward == pytest.approx(-0.15447193334829623)


@pytest.mark.parametrize(
    ("outcome", "expected", "key"),
    [("ground", -10.0, "loss"), ("wrong_contact", -10.0, "loss"), ("timeout", -20.0, "timeout")],
)
def test_report_losses(outcome, expected, key):
    r = Reward(mode="report")
    r.reset(1.0)
    assert r(outcome, 0.5, 7) == (expected, {key: expected})


def test_reset_clears_the_filter():
    r = Reward(mode="report")
    r.reset(1.0)
    r(None, 0.5, 1)
    assert r.avg_delta != 0.0
    r.reset(2.0)
    assert (r.avg_delta, r.prev_distance) == (0.0, 2.0)


# -- the project template's linear reward (the student ports') ----------------------------------
def test_linear_interim_is_scale_times_the_low_passed_approach_plus_offset():
    r = Reward(mode="linear", k=100.0, loss=30.0, alpha=0.2, scale=20.0, offset=-0.1)
    r.reset(1.0)
    # avg = 0.2 * 0 + 0.8 * 0.1 = 0.08, then 0.2 * 0.08 + 0.8 * (-0.05) = -0.024
    assert r(None, 0.9, 1) == (pytest.approx(20 * 0.08 - 0.1), {"progress": pytest.approx(1.5)})
    assert r(None, 0.95, 2)[0] == pytest.approx(20 * -0.024 - 0.1)


@pytest.mark.parametrize("outcome", ["ground", "wrong_contact", "timeout"])
def test_linear_wins_k_and_every_loss_costs_the_same(outcome):
    r = Reward(mode="linear", k=100.0, loss=30.0)
    r.reset(1.0)
    assert r("win", 0.5, 40) == (100.0, {"win": 100.0})  # no speed bonus, unlike the report's
    assert r(outcome, 0.5, 7) == (-30.0, {outcome: -30.0})
    assert Reward(mode="linear", k=20.0)(outcome, 0.5, 7)[0] == -20.0  # loss None: -K


# -- the lesson's modes ---------------------------------------------------------------------------
def test_sparse():
    r = Reward(mode="sparse")
    r.reset(1.0)
    assert r(None, 0.9, 1)[0] == 0.0
    assert r("ground", 0.9, 2)[0] == 0.0
    assert r("timeout", 0.9, 3)[0] == 0.0
    assert r("wrong_contact", 0.9, 4)[0] == 0.0
    assert r("win", 0.0, 5) == (1.0, {"win": 1.0})


def test_shaped_is_minus_distance():
    r = Reward(mode="shaped")
    r.reset(1.0)
    assert r(None, 0.9, 1) == (-0.9, {"distance": -0.9})
    assert r(None, 0.25, 2)[0] == -0.25
    assert r("win", 0.0, 3)[0] == 0.0


def test_misshaped_is_six_times_the_approach():
    r = Reward(mode="misshaped")
    r.reset(1.0)
    assert r(None, 0.9, 1)[0] == pytest.approx(0.6)  # 6 (1.0 - 0.9)
    assert r(None, 0.85, 2)[0] == pytest.approx(0.3)  # 6 (0.9 - 0.85)
    assert r(None, 0.95, 3)[0] == pytest.approx(-0.6)  # 6 (0.85 - 0.95): moving away
    assert r("win", 0.95, 4)[0] == 0.0  # no approach, no reward, even on a win


def test_potential_based_shaping():
    r = Reward(mode="potential", gamma=0.9)
    r.reset(1.0)
    # 0 + 0.9 * (-0.9) - (-1.0) = 0.19
    reward, terms = r(None, 0.9, 1)
    assert reward == pytest.approx(0.19)
    assert terms == {"win": 0.0, "shaping": pytest.approx(0.19)}
    # 0 + 0.9 * (-0.5) - (-0.9) = 0.45
    assert r(None, 0.5, 2)[0] == pytest.approx(0.45)
    # win: Phi(terminal) = 0 -> 1 + 0.9 * 0 - (-0.5) = 1.5
    assert r("win", 0.0, 3)[0] == pytest.approx(1.5)


@pytest.mark.parametrize("outcome", ["ground", "wrong_contact"])
def test_potential_losses_are_terminal(outcome):
    r = Reward(mode="potential", gamma=0.9)
    r.reset(0.5)
    assert r(outcome, 0.4, 1)[0] == pytest.approx(0.5)  # 0 + 0.9 * 0 - (-0.5)


def test_potential_timeout_is_not_terminal():
    # a timeout truncates the episode; the state there still has its potential -distance
    r = Reward(mode="potential", gamma=0.9)
    r.reset(0.5)
    assert r("timeout", 0.4, 1)[0] == pytest.approx(0.14)  # 0.9 * (-0.4) + 0.5


def test_potential_shaping_telescopes():
    # gamma = 1: the shaping terms over an episode sum to Phi(s_T) - Phi(s_0) = d_0 - 0 on a win
    r = Reward(mode="potential", gamma=1.0)
    r.reset(1.2)
    total = sum(r(None, d, t)[1]["shaping"] for t, d in enumerate([1.0, 1.1, 0.7, 0.3], 1))
    total += r("win", 0.0, 5)[1]["shaping"]
    assert total == pytest.approx(1.2)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"mode": "bogus"}, "reward"),
        ({"alpha": 1.5}, "alpha"),
        ({"epsilon": -0.1}, "epsilon"),
        ({"alpha1": 1.0}, "alpha1"),
        ({"beta": 0.0}, "beta"),
        ({"k": 0.0}, "k"),
        ({"max_steps": 0}, "max_steps"),
        ({"gamma": 1.5}, "gamma"),
    ],
)
def test_bad_reward_parameters(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Reward(**kwargs)


# -- the env's rewards ---------------------------------------------------------------------------
def env_episodes(env, seed, steps):
    """(reset info, [(reward, info), ...]) per episode of seeded random actions."""
    rng = np.random.default_rng(seed)
    _, info = env.reset(seed=seed)
    episodes, current = [], (info, [])
    for _ in range(steps):
        _, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space.n)))
        current[1].append((reward, info))
        if terminated or truncated:
            episodes.append(current)
            _, info = env.reset()
            current = (info, [])
    if current[1]:
        episodes.append(current)
    return episodes


def report_by_hand(d0, steps, alpha, alpha1, beta, epsilon, k, t_max):
    """The report's reward written out again, from the infos' distances and outcomes alone."""
    out, prev, avg = [], d0, 0.0
    for info in steps:
        d, outcome, t = info["distance"], info["outcome"], info["step"]
        avg = alpha * avg + (1 - alpha) * (prev - d)
        prev = d
        if outcome == "win":
            out.append(k * (1 + (1 - t / t_max)))
        elif outcome in ("ground", "wrong_contact"):
            out.append(-k)
        elif outcome == "timeout":
            out.append(-2 * k)
        else:
            out.append(beta * (1 - math.exp(alpha1 * avg) - epsilon))
    return out


@pytest.mark.parametrize("objective", ["arm", "gripper"])
def test_env_report_rewards_recomputed_from_info(make_env, objective):
    env = make_env(objective=objective, max_steps=25)
    p = TABLE1[objective]
    episodes = env_episodes(env, seed=4, steps=120)
    outcomes = {info["outcome"] for _, steps in episodes for _, info in steps}
    assert "timeout" in outcomes and None in outcomes
    for reset_info, steps in episodes:
        rewards = [r for r, _ in steps]
        infos = [i for _, i in steps]
        expected = report_by_hand(
            reset_info["distance"],
            infos,
            p["alpha"],
            p["alpha1"],
            p["beta"],
            p["epsilon"],
            10.0,
            25,
        )
        np.testing.assert_allclose(rewards, expected, rtol=1e-12, atol=1e-12)
        for reward, info in steps:
            assert sum(info["reward_terms"].values()) == reward


def test_env_win_reward_recomputed(make_env):
    env = make_env()
    _, info0 = env.reset(seed=0)
    infos, rewards = [], []
    for _ in range(11):  # the arm-objective win from rest (tests/test_env.py)
        _, reward, _, _, info = env.step(0)
        infos.append(info)
        rewards.append(reward)
    assert infos[-1]["outcome"] == "win"
    expected = report_by_hand(info0["distance"], infos, 0.8, -4.0, 1.0, 0.2, 10.0, 100)
    np.testing.assert_allclose(rewards, expected, rtol=1e-12)
    assert rewards[-1] == pytest.approx(18.9)
    assert all(r > -0.2 for r in rewards[:-1])  # approaching all the way: better than idling


@pytest.mark.parametrize("mode", ["sparse", "shaped", "misshaped", "potential"])
def test_env_lesson_rewards_recomputed_from_info(make_env, mode):
    env = make_env(reward=mode, max_steps=20, gamma=0.9)
    for reset_info, steps in env_episodes(env, seed=7, steps=60):
        prev = reset_info["distance"]
        for reward, info in steps:
            d, outcome = info["distance"], info["outcome"]
            expected = {
                "sparse": 1.0 if outcome == "win" else 0.0,
                "shaped": -d,
                "misshaped": 6 * (prev - d),
                "potential": (1.0 if outcome == "win" else 0.0)
                + 0.9 * (0.0 if outcome in ("win", "ground", "wrong_contact") else -d)
                + prev,
            }[mode]
            assert reward == pytest.approx(expected, abs=1e-12)
            assert sum(info["reward_terms"].values()) == reward
            prev = d


def test_env_linear_rewards_recomputed_from_info(make_env):
    env = make_env(
        reward="linear", reward_k=100.0, reward_loss=30.0, reward_scale=20.0,
        reward_offset=-0.1, reward_alpha=0.2, max_steps=20,
    )  # fmt: skip
    outcomes = set()
    for reset_info, steps in env_episodes(env, seed=3, steps=80):
        prev, avg = reset_info["distance"], 0.0
        for reward, info in steps:
            d, outcome = info["distance"], info["outcome"]
            avg = 0.2 * avg + 0.8 * (prev - d)
            expected = {None: 20.0 * avg - 0.1, "win": 100.0}.get(outcome, -30.0)
            assert reward == pytest.approx(expected, abs=1e-12)
            outcomes.add(outcome)
            prev = d
    assert "timeout" in outcomes  # a loss was met, not only interim steps
