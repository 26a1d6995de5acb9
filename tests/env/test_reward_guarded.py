"""reward=guarded: a crash is never the cheaper return. The inequality is checked on the
Reward class itself, over arbitrary distance sequences, and on the real arm."""

from __future__ import annotations

import copy

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pixelreach.env.reward_guarded import crash_penalty, step_cost
from pixelreach.env.rewards import Reward

distances = st.floats(0.0, 10.0, allow_nan=False)  # past D_CAP too: the bound must still hold
params = st.fixed_dictionaries(
    {
        "k": st.floats(0.1, 100.0),
        "beta": st.floats(0.01, 100.0),
        "gamma": st.floats(0.0, 1.0),
        "max_steps": st.integers(1, 200),
    }
)


def discounted(rewards: list[float], gamma: float) -> float:
    return sum(r * gamma**i for i, r in enumerate(rewards))


def play(r: Reward, path: list[float], first: int, outcome_last: str | None) -> list[float]:
    """The rewards of steps first, first + 1, ... ending at the distances ``path``."""
    rewards = []
    for i, d in enumerate(path):
        last = i == len(path) - 1
        rewards.append(r(outcome_last if last else None, d, first + i)[0])
    return rewards


@settings(max_examples=150, derandomize=True, deadline=None)
@given(p=params, start=distances, before=st.lists(distances, max_size=200), data=st.data())
def test_crashing_next_is_below_every_continuation_to_the_timeout(p, start, before, data):
    r = Reward(mode="guarded", **p)
    r.reset(start)
    t_max = p["max_steps"]
    before = before[: t_max - 1]  # the steps already taken, none of them terminal
    play(r, before, 1, None)
    t = len(before) + 1  # the next step's number
    crash_d, *_ = data.draw(st.lists(distances, min_size=1, max_size=1))
    crash = data.draw(st.sampled_from(["ground", "wrong_contact"]))
    onward = data.draw(st.lists(distances, min_size=t_max - t + 1, max_size=t_max - t + 1))

    crashed = discounted(play(copy.deepcopy(r), [crash_d], t, crash), p["gamma"])
    timed_out = discounted(play(copy.deepcopy(r), onward, t, "timeout"), p["gamma"])
    assert crashed <= timed_out - p["k"] * (1 - 1e-9)


@settings(max_examples=150, derandomize=True, deadline=None)
@given(p=params, start=distances, data=st.data())
def test_undiscounted_a_whole_crashed_episode_is_below_every_timed_out_one(p, start, data):
    p = {**p, "gamma": 1.0}  # the shaping telescopes over a whole episode only undiscounted
    t_max = p["max_steps"]
    crash_at = data.draw(st.integers(1, t_max))
    crash_path = data.draw(st.lists(distances, min_size=crash_at, max_size=crash_at))
    timeout_path = data.draw(st.lists(distances, min_size=t_max, max_size=t_max))
    episodes = []
    for path, end in ((crash_path, "ground"), (timeout_path, "timeout")):
        r = Reward(mode="guarded", **p)
        r.reset(start)
        episodes.append(sum(play(r, path, 1, end)))
    assert episodes[0] < episodes[1]


def test_the_reports_reward_fails_the_same_inequality():
    """Why the mode exists: under the report's, crashing on step 1 beats searching 100 steps
    without approaching, so the test above would catch it."""
    r = Reward(mode="report", alpha=0.6, epsilon=0.2, beta=4.0)  # Table 1, gripper
    r.reset(1.0)
    crashed = sum(play(copy.deepcopy(r), [1.0], 1, "ground"))
    timed_out = sum(play(copy.deepcopy(r), [1.0] * 100, 1, "timeout"))
    assert crashed > timed_out


def test_terms_sum_and_name_each_part():
    r = Reward(mode="guarded", k=10.0, beta=4.0, gamma=0.9, max_steps=100)
    r.reset(1.0)
    reward, terms = r(None, 0.5, 1)
    assert terms == {"shaping": pytest.approx(4.0 * (0.9 * -0.5 + 1.0)), "step": -0.05}
    assert reward == pytest.approx(sum(terms.values()))
    _, terms = r("ground", 0.4, 2)
    assert terms["crash"] == -crash_penalty(r) == pytest.approx(-(4.0 * 3.0 + 5.0 + 10.0))
    _, terms = r("win", 0.0, 3)
    assert terms["win"] == pytest.approx(10.0 * (2 - 3 / 100)) and step_cost(r) == 0.05


def test_a_ground_crash_on_the_real_arm_costs_the_penalty(make_env):
    env = make_env(objective="arm", reward="guarded")
    env.reset(seed=0)
    for action in [2] * 12 + [0] * 10:  # as test_env's ground crash from rest
        *_, terminated, _, info = env.step(action)
        if terminated:
            break
    assert info["outcome"] == "ground"
    assert info["reward_terms"]["crash"] == pytest.approx(-crash_penalty(env.task.reward_fn))


def test_the_point_task_bounds_its_reward_by_its_own_episode_length(make_env):
    """The bound counts t_max steps of cost: the task must pass its own max_steps."""
    env = make_env(task="point", control="torque", reward="guarded", max_steps=250)
    assert env.task.reward_fn.max_steps == 250
