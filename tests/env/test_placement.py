"""Harder tube placements: the line draw, the moving tube, the annulus around a widened base,
evaluation placements and the curriculum level."""

import math

import numpy as np
import pytest

from pixelreach.checks import ConfigError


def tube_xy(env):
    pos = env.sim.body_position(env.world.tube)
    return pos[0], pos[1]


def idle(env, steps):
    """Step joint1 back and forth (never touches anything); the tube x after each step."""
    xs = []
    for i in range(steps):
        *_, terminated, truncated, info = env.step(i % 2)
        assert not terminated and not truncated
        xs.append(info["target_x"])
    return xs


# -- the line ---------------------------------------------------------------------------------
def test_line_draws_within_and_across_its_range(make_env):
    env = make_env(target_randomize=True, target_x_range=[0.95, 1.25], obs="state")
    xs = np.array([env.reset(seed=s)[1]["target_x"] for s in range(150)])
    assert xs.min() >= 0.95 and xs.max() <= 1.25
    assert xs.min() < 0.97 and xs.max() > 1.23  # spans it
    np.testing.assert_allclose(tube_xy(env), [xs[-1], 0.0])


# -- the moving tube --------------------------------------------------------------------------
def test_moving_tube_slides_at_its_speed_and_turns_at_the_ends(make_env):
    env = make_env(target_speed=0.5, target_x_range=[0.9, 1.3], obs="state")
    _, info = env.reset(seed=0, options={"target_x": 1.02, "target_direction": 1})
    xs = [info["target_x"]] + idle(env, 20)
    travel = 0.5 * 0.1  # m/s x s per step
    expected, x, d = [1.02], 1.02, 1
    for _ in range(20):  # the same walk, reflected by hand
        x += d * travel
        if x > 1.3:
            x, d = 2.6 - x, -1
        elif x < 0.9:
            x, d = 1.8 - x, 1
        expected.append(x)
    np.testing.assert_allclose(xs, expected, atol=1e-12)
    assert min(xs) >= 0.9 and max(xs) <= 1.3
    assert max(xs) == pytest.approx(1.28) and min(xs) == pytest.approx(0.92)  # turned at both
    steps = np.abs(np.diff(xs))
    straight = steps[np.isclose(steps, travel)]
    assert len(straight) >= 16  # a full speed step except where it turned
    np.testing.assert_allclose(tube_xy(env), [xs[-1], 0.0])


def test_moving_tube_follows_step_seconds(make_env):
    env = make_env(target_speed=0.4, step_seconds=0.05, obs="state")
    _, info = env.reset(seed=0, options={"target_x": 1.0, "target_direction": -1})
    assert idle(env, 1)[0] == pytest.approx(1.0 - 0.4 * 0.05)


def test_moving_tube_start_and_direction_follow_the_seed(make_env):
    env = make_env(target_speed=0.3, obs="state")
    starts = {}
    for seed in range(12):
        _, info = env.reset(seed=seed)
        starts[seed] = (info["target_x"], env.task.direction)
        assert 0.9 <= info["target_x"] <= 1.3
    assert {d for _, d in starts.values()} == {1, -1}
    assert env.reset(seed=5)[1]["target_x"] == starts[5][0] and env.task.direction == starts[5][1]


def test_moving_tube_resumes_exactly_mid_episode(make_env, helpers):
    kwargs = {"target_speed": 1.0}  # 0.1 m a step: turns every 4 steps in the 0.4 m range
    env = make_env(**kwargs)
    rng = np.random.default_rng(0)
    env.reset(seed=4)
    for _ in range(7):
        env.step(int(rng.integers(4)))
    state = env.get_state()
    actions = [int(a) for a in rng.integers(4, size=10)]
    unbroken = [env.step(a) for a in actions]
    other = make_env(**kwargs)
    other.reset(seed=99)
    other.set_state(state)
    resumed = [other.step(a) for a in actions]
    for (o1, r1, t1, tr1, i1), (o2, r2, t2, tr2, i2) in zip(unbroken, resumed, strict=True):
        np.testing.assert_array_equal(o1, o2)
        assert (r1, t1, tr1) == (r2, t2, tr2)
        helpers.assert_infos_equal([i1], [i2])
    assert len({round(i[4]["target_x"], 9) for i in unbroken}) > 3  # it did move


# -- the annulus --------------------------------------------------------------------------------
ANNULUS = {
    "target_placement": "annulus",
    "dof": 3,
    "target_radius_range": [0.9, 1.3],
    "target_angle_range": [-1.5, 1.5],
    "base_limit": 1.6,
}


def test_annulus_places_the_tube_within_its_radii_and_angles(make_env):
    env = make_env(obs="state", **ANNULUS)
    polar = []
    for seed in range(150):
        obs, info = env.reset(seed=seed)
        x, y, z = info["target"]
        np.testing.assert_allclose(tube_xy(env), [x, y])
        np.testing.assert_allclose(obs[-3:], [x, y, z], atol=1e-6)  # the state shows it
        polar.append((math.hypot(x, y), math.atan2(y, x)))
    r, a = np.array(polar).T
    assert r.min() >= 0.9 - 1e-12 and r.max() <= 1.3 + 1e-12
    assert a.min() >= -1.5 and a.max() <= 1.5
    assert r.min() < 0.93 and r.max() > 1.27 and a.min() < -1.4 and a.max() > 1.4


def test_annulus_option_puts_the_tube_at_that_radius_and_angle(make_env):
    env = make_env(**ANNULUS)
    _, info = env.reset(seed=0, options={"target_radius": 1.15, "target_angle": 1.2})
    np.testing.assert_allclose(info["target"][:2], [1.15 * math.cos(1.2), 1.15 * math.sin(1.2)])
    np.testing.assert_allclose(tube_xy(env), info["target"][:2])
    # the tube's box sits there too: the distance is to the placed tube
    assert info["distance"] == pytest.approx(env.task.distance())


def test_widened_base_turns_past_the_urdf_limit_and_touches_the_tube(make_env):
    env = make_env(**ANNULUS)
    env.reset(seed=0, options={"target_radius": 1.15, "target_angle": 1.2})
    for _ in range(8):  # the base + 0.15 rad each: 1.2 rad, past the URDF's 0.75
        *_, terminated, _, info = env.step(0)
        assert not terminated
    assert info["angles"][0] == pytest.approx(1.2)
    for _ in range(20):  # then joint1 + until the arm touches the tube, as at rest along x
        _, reward, terminated, truncated, info = env.step(2)
        if terminated or truncated:
            break
    assert info["outcome"] == "win" and terminated
    assert env.world.touch().links
    env.reset(seed=0, options={"target_radius": 1.15, "target_angle": 1.2})
    for _ in range(12):
        _, _, _, _, info = env.step(0)
    assert info["angles"][0] == pytest.approx(1.6)  # clamped at base_limit
    assert info["joint_limit_hits"] == 1


@pytest.mark.parametrize("hard", [False, True])
def test_widened_base_is_the_torque_arms_end_stop(make_env, hard):
    env = make_env(control="torque", obs="state", dof=3, base_limit=2.0, hard_joint_limits=hard)
    env.reset(seed=0)
    top = 0.0
    for _ in range(40):
        obs, *_, info = env.step(np.array([1.0, 0.0, 0.0], np.float32))
        top = max(top, env.arm.read_angles()[0][0])
    # past the URDF's 0.75 (pybullet's constraint was moved too), and stopped at 2.0
    assert top == pytest.approx(2.0, abs=1e-9 if hard else 0.05)
    assert info["angles"][0] == pytest.approx(2.0, abs=1e-5)  # pressed on it
    assert info["joint_limit_hits"] == 1


# -- evaluation placements and the curriculum -----------------------------------------------
def test_line_evaluation_placements_span_the_range_with_its_ends(make_env):
    env = make_env(target_randomize=True)
    before = env.np_random.bit_generator.state
    placements = env.evaluation_placements(5, seed=3)
    assert env.np_random.bit_generator.state == before  # the training draws are untouched
    assert sorted(p["target_x"] for p in placements) == pytest.approx([0.9, 1.0, 1.1, 1.2, 1.3])
    assert placements == env.evaluation_placements(5, seed=3)
    other = env.evaluation_placements(5, seed=4)
    assert sorted(map(str, other)) == sorted(map(str, placements))
    for p in placements:  # reset honours each exactly
        assert env.reset(seed=0, options=p)[1]["target_x"] == p["target_x"]


def test_annulus_evaluation_placements_are_rings_by_angles(make_env):
    env = make_env(**ANNULUS)
    placements = env.evaluation_placements(9)
    assert {p["target_radius"] for p in placements} == {0.9, 1.1, 1.3}
    assert {p["target_angle"] for p in placements} == {-1.5, 0.0, 1.5}
    assert len({tuple(p.values()) for p in placements}) == 9
    assert len(env.evaluation_placements(7)) == 7
    for p in placements:
        _, info = env.reset(seed=0, options=p)
        r, a = p["target_radius"], p["target_angle"]
        assert info["target"][:2] == [r * math.cos(a), r * math.sin(a)]


def test_moving_evaluation_placements_give_start_and_direction(make_env):
    env = make_env(target_speed=0.2)
    placements = env.evaluation_placements(6, seed=1)
    assert {p["target_direction"] for p in placements} == {1, -1}
    assert min(p["target_x"] for p in placements) == 0.9
    assert max(p["target_x"] for p in placements) == 1.3
    for p in placements:
        _, info = env.reset(seed=0, options=p)
        assert (info["target_x"], env.task.direction) == (p["target_x"], p["target_direction"])


def test_fixed_tube_evaluation_placements_are_its_x(make_env):
    assert make_env().evaluation_placements(3) == [{"target_x": 1.15}] * 3


@pytest.mark.parametrize(
    ("kwargs", "key", "full"),
    [
        ({"target_randomize": True}, "target_x", (0.9, 1.3)),
        ({"target_speed": 0.1}, "target_x", (0.9, 1.3)),
        (ANNULUS, "target_radius", (0.9, 1.3)),
        (ANNULUS, "target_angle", (-1.5, 1.5)),
    ],
)
def test_difficulty_shrinks_the_range_about_its_centre(make_env, kwargs, key, full):
    env = make_env(obs="state", **kwargs)

    coordinate = {
        "target_x": lambda x, y: x,
        "target_radius": math.hypot,
        "target_angle": lambda x, y: math.atan2(y, x),
    }

    def drawn():
        targets = [env.reset(seed=seed)[1]["target"][:2] for seed in range(60)]
        return np.array([coordinate[key](x, y) for x, y in targets])

    centre, half = (full[0] + full[1]) / 2, (full[1] - full[0]) / 2
    env.set_difficulty(0.25)
    quarter = drawn()
    assert quarter.min() >= centre - half / 4 - 1e-9 and quarter.max() <= centre + half / 4 + 1e-9
    assert quarter.max() - quarter.min() > half / 4  # and spans the quarter
    assert env.get_state()["task"]["level"] == 0.25
    env.set_difficulty(0.0)
    np.testing.assert_allclose(drawn(), centre, atol=1e-12)
    env.set_difficulty(1.0)
    full_draws = drawn()
    assert full_draws.max() - full_draws.min() > 1.5 * half  # back to the full range


def test_difficulty_is_resumed_and_checked(make_env):
    env = make_env(target_randomize=True)
    env.reset(seed=0)
    env.set_difficulty(0.5)
    other = make_env(target_randomize=True)
    other.reset(seed=1)
    other.set_state(env.get_state())
    assert other.task.level == 0.5
    with pytest.raises(ConfigError, match=r"^difficulty=1.5 must be in \[0.0, 1.0\]$"):
        env.set_difficulty(1.5)
