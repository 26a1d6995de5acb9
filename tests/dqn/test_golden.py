"""The default agent's short seeded trajectory (14 steps on the dot env) against golden data.

- Bit for bit: its digest (actions, losses and mean Q to 5 significant digits, the final
  parameter sum) equals the one the reference code computed on a machine whose torch kernels
  compute what this one's do; other machines skip it (`make golden` records them).
- The behaviour guard: the same actions, and the first updates' figures to the digits that
  tests/golden/guard.py states, on every machine."""

import pytest

from tests.golden.guard import agent_mismatches
from tests.golden.record import GUARD
from tests.golden.sets import golden_digests
from tests.golden.trajectories import AGENT_CONFIGS, agent_digest, agent_trajectory, load_guard


@pytest.fixture(scope="module")
def guard():
    return load_guard(GUARD)["agent"]


@pytest.mark.parametrize("name", list(AGENT_CONFIGS))
def test_default_agent_trajectory_is_unchanged(name):
    assert agent_digest(agent_trajectory(name)) == golden_digests("agent")[name]


@pytest.mark.parametrize("name", list(AGENT_CONFIGS))
def test_default_agent_matches_the_reference_behaviour(name, guard):
    assert agent_mismatches(agent_trajectory(name), guard[name]) == []


@pytest.mark.parametrize(
    ("change", "seen"),
    [({"lr": 0.0101}, "actions"), ({"gamma": 0.901}, "loss"), ({"lr": 0.01001}, "loss")],
)
def test_the_guard_sees_a_small_change_of_the_update(guard, change, seen):
    """A learning rate 1 % or 0.1 % higher, a discount 0.1 % higher: each is caught."""
    problems = agent_mismatches(agent_trajectory("dqn", **change), guard["dqn"])
    assert problems and problems[0].startswith(seen), problems
