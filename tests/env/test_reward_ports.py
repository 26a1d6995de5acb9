"""The four other ports' reward modes against their formulas on steps worked out by hand, then
the env's side: the touching links and the boxes' x that it hands them."""

import math

import pytest

from pixelreach.env.rewards import Reward


def steps(reward: Reward, start: float, *moves) -> list[dict]:
    """The terms of each ``(outcome, distance, extra Step fields)`` after a reset at ``start``."""
    reward.reset(start)
    out = []
    for t, (outcome, distance, seen) in enumerate(moves, 1):
        total, terms = reward(outcome, distance, t, **seen)
        assert total == pytest.approx(sum(terms.values()))
        out.append(terms)
    return out


def test_croomjm_pays_by_the_touched_link():
    r = Reward(mode="croomjm", k=50.0, loss=10.0, alpha=0.3)
    interim = steps(r, 1.0, (None, 0.9, {}), (None, 0.85, {}))
    # <d>: 0.7 x 0.1 = 0.07, then 0.3 x 0.07 + 0.7 x 0.05 = 0.056, unscaled
    assert [t["progress"] for t in interim] == pytest.approx([0.07, 0.056])
    base = {"links": frozenset({"gripperbase", "gripper_middle"})}
    (win,) = steps(r, 1.0, ("win", 0.0, base))
    assert win == {"win": 50.0}
    (forearm,) = steps(r, 1.0, ("win", 0.0, {"links": frozenset({"link2"})}))
    assert forearm == {"win": 5.0}
    ground, timeout = steps(r, 1.0, ("ground", 0.5, {}), ("timeout", 0.5, {}))
    assert ground == {"ground": -10.0} and timeout == {"timeout": -1.0}


def test_mitsunami_reads_the_gripper_and_tube_x():
    r = Reward(mode="mitsunami", k=100.0, loss=100.0, alpha=0.9)
    short = {"probe_min_x": 1.0, "tube_min_x": 1.1}  # dx = -0.1: the gripper short of the tube
    terms = steps(r, 0.5, (None, 0.3, short), (None, 0.35, short), (None, 0.5, short))
    # <d> = 0.1 x 0.2 = 0.02 > 0.01: 100 (1 - tanh 0.3) = 70.8687..., -100 dx = +10
    assert terms[0]["closeness"] == pytest.approx(100.0 * (1.0 - 0.2913126124515909))
    assert terms[0]["x_offset"] == pytest.approx(10.0)
    # <d> = 0.9 x 0.02 + 0.1 x -0.05 = 0.013, still approaching: 100 (1 - tanh 0.35)
    assert terms[1]["closeness"] == pytest.approx(100.0 * (1.0 - 0.3363755443363322))
    # <d> = 0.9 x 0.013 + 0.1 x -0.15 = -0.0033: LOSS - 10 d = -100 - 5
    assert sum(terms[2].values()) == pytest.approx(-105.0)
    past = {"probe_min_x": 1.2, "tube_min_x": 1.1}  # dx = +0.1
    (ground,) = steps(r, 0.5, ("ground", 0.2, past))
    assert sum(ground.values()) == pytest.approx(-1000.0 + 50.0)  # 10 LOSS + 500 dx
    assert steps(r, 0.5, ("win", 0.0, past)) == [{"win": 10_000.0}]
    assert steps(r, 0.5, ("wrong_contact", 0.0, past)) == [{"wrong_contact": -20.0}]
    assert steps(r, 0.5, ("timeout", 0.4, past)) == [{"timeout": -1000.0}]


def test_kjames88_is_quadratic_in_the_distance_and_knows_the_wrong_link():
    r = Reward(mode="kjames88", k=100.0, loss=100.0)
    closer, farther = steps(r, 1.0, (None, 0.5, {}), (None, 0.6, {}))
    assert sum(closer.values()) == pytest.approx(0.9 - 1.0)  # (2.5 - 0.25) / 2.5 - 1
    assert sum(farther.values()) == pytest.approx(0.856 - 1.0 - 1.0)  # and -1: d grew
    middle = {"links": frozenset({"gripper_middle", "link2"})}
    assert steps(r, 1.0, ("wrong_contact", 0.0, middle)) == [{"wrong_contact": -50.0}]
    other = {"links": frozenset({"link2"})}
    assert steps(r, 1.0, ("wrong_contact", 0.0, other)) == [{"wrong_contact": -25.0}]
    assert steps(r, 1.0, ("win", 0.0, {})) == [{"win": 100.0}]
    assert steps(r, 1.0, ("ground", 0.3, {}), ("timeout", 0.3, {})) == [
        {"ground": -100.0},
        {"timeout": -100.0},
    ]


def test_luisfelipewb_pays_the_sign_of_the_approach():
    r = Reward(mode="luisfelipewb", k=100.0, loss=50.0, alpha=0.05)
    terms = steps(r, 1.0, (None, 0.9, {}), (None, 0.95, {}), (None, 0.95, {}))
    # <d>: 0.95 x 0.1 = 0.095 > 0; 0.05 x 0.095 - 0.95 x 0.05 = -0.04275; then -0.0021375
    assert [t["approach"] for t in terms] == [1.0, -2.0, -2.0]
    assert steps(r, 1.0, ("win", 0.0, {})) == [{"win": 100.0}]
    assert steps(r, 1.0, ("ground", 0.2, {})) == [{"ground": -50.0}]
    assert steps(r, 1.0, ("wrong_contact", 0.0, {})) == [{"wrong_contact": -50.0}]
    assert steps(r, 1.0, ("timeout", 0.2, {})) == [{"timeout": -10.0}]


def test_luisfelipewb_stops_paying_a_stalled_arm_as_its_float_did():
    """One step 4 cm closer, then a stall: <d> = 0.95 x 0.04 = 0.038, then 0.038 x 0.05^k. In
    a C++ float that is 63 steps of the smallest subnormal (2^-149) at k = 32, 3 at k = 33
    and 0 at k = 34; in double precision it stays positive for about 250 steps."""
    r = Reward(mode="luisfelipewb", k=100.0, loss=50.0, alpha=0.05)
    moves = [(None, 0.96, {})] * 36
    paid = [t["approach"] for t in steps(r, 1.0, *moves)]
    assert paid == [1.0] * 34 + [-2.0] * 2  # the approach, 33 stalled steps, then FARTHER


@pytest.mark.parametrize(
    ("actions", "link", "paid"), [([0], "link2", 5.0), ([0, 2], "gripperbase", 50.0)]
)
def test_the_env_hands_the_touching_links_to_the_reward(make_env, actions, link, paid):
    """croomjm's links: joint1 forward alone lays the forearm on the tube; with joint2 too the
    gripper base gets there first (fixed tube, kinematic position control)."""
    env = make_env(
        reward="croomjm",
        obs="state",
        win_links=["link2", "gripperbase"],
        wrong_contact="ignore",
        reward_k=50.0,
        reward_loss=10.0,
    )
    env.reset(seed=0)
    for t in range(60):
        _, reward, terminated, truncated, info = env.step(actions[t % len(actions)])
        if terminated or truncated:
            break
    assert info["outcome"] == "win" and link in env.task.world.touch().links
    assert reward == paid


def test_the_env_hands_the_boxes_x_to_the_reward(make_env):
    """mitsunami's x terms, recomputed from the probe's and the tube's boxes after each step."""
    env = make_env(reward="mitsunami", obs="state", reward_k=100.0, reward_loss=100.0)
    env.reset(seed=0)
    avg, prev, branches = 0.0, env.task.distance(), set()
    for t in range(12):
        _, reward, terminated, truncated, info = env.step([0, 2, 1][t % 3])
        d = info["distance"]
        avg = env.reward_fn.alpha * avg + (1 - env.reward_fn.alpha) * (prev - d)
        prev = d
        dx = env.task.arm.middle_aabb()[0, 0] - env.task.world.tube_aabb()[0, 0]
        if info["outcome"] is None and avg > 0.01:
            assert reward == pytest.approx(100.0 * (1.0 - math.tanh(d)) - 100.0 * dx)
            branches.add("approaching")
        elif info["outcome"] is None:
            assert reward == pytest.approx(-100.0 - 10.0 * d)
            branches.add("idle")
        if terminated or truncated:
            break
    assert branches == {"approaching", "idle"}
