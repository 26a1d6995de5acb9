"""The lesson's hill-climbed linear torque policy (python -m pixelreach.lesson)."""

import json

import numpy as np
import pytest

from pixelreach.lesson import hill_climb as lesson


@pytest.fixture
def shaped_env():
    env = lesson.lesson_env("shaped", max_steps=30)
    yield env
    env.close()


def test_goal_pose_puts_the_tip_inside_the_tube_top(shaped_env):
    for x in (0.95, 1.15, 1.3):
        q = lesson.goal_pose(x, 0.15)
        shaped_env.arm.set_angles(q)
        np.testing.assert_allclose(
            shaped_env.arm.tip()[[0, 2]], [x, 0.15 - lesson.INSET], atol=1e-5
        )
        assert shaped_env.arm.lower[1] <= q[1] <= shaped_env.arm.upper[1]


def test_features_are_errors_and_velocities():
    obs = np.array([0.1, 0.2, 0.3, -0.4, 1.15, 0.0, 0.075], np.float32)
    f = lesson.features(obs)
    np.testing.assert_allclose(f[:2], lesson.goal_pose(1.15, 0.15) - [0.1, 0.2], atol=1e-6)
    np.testing.assert_allclose(f[2:], [0.3, -0.4])


def test_hill_climber_improves_the_shaped_return(shaped_env):
    climb = lesson.hill_climb(shaped_env, episodes=60, sigma=0.25, seed=0)
    # W = 0 holds the arm still 1.8 m away for 30 steps; a kept W gets there in ~1 s
    assert climb.first_return < -20.0
    # measured on an AMD EPYC (Zen 5): a gain of 35.4-37.0 over seeds 0-4, and the same figures
    # under five OpenBLAS and torch kernel settings. Whether a tried W also touches the tube
    # within 60 episodes depends on the seed (seeds 1 and 2 do not), so that is not asserted.
    assert climb.best_return > climb.first_return + 10.0
    again = lesson.hill_climb(shaped_env, episodes=60, sigma=0.25, seed=0)
    assert again.best_return == climb.best_return  # seeded
    np.testing.assert_array_equal(again.best_w, climb.best_w)


def test_kept_weights_only_ever_improve(shaped_env):
    climb = lesson.hill_climb(shaped_env, episodes=40, sigma=0.25, seed=1)
    replay = lesson.rollout(shaped_env, climb.best_w, seed=0)
    assert replay.ret == pytest.approx(climb.best_return)  # the env is deterministic
    assert climb.best_return == max([climb.first_return] + [e.ret for e in climb.episodes])


def test_cli_prints_a_row_per_mode_and_writes_json(tmp_path, capsys):
    out = tmp_path / "lesson.json"
    code = lesson.main(
        [
            "--episodes",
            "30",
            "--seeds",
            "1",
            "--modes",
            "shaped,sparse",
            "--max-steps",
            "30",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert "shaped" in text and "sparse" in text and "'default' sim gap" in text
    data = json.loads(out.read_text())
    assert [r["mode"] for r in data["rows"]] == ["shaped", "sparse"]
    row = data["rows"][0]
    assert 0.0 <= row["last30.reach_rate"] <= 1.0 and row["gap_last30.max_tip_speed"] > 0
    assert data["config"]["gap"] == "default" and data["config"]["sim_gap"]["latency"] == 1
    assert sum(row["runs"][0]["gap_last30"]["outcomes"].values()) == lesson.WINDOW


def test_cli_rejects_a_bad_gap_preset(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        lesson.main(["--gap", "bogus", "--out", str(tmp_path / "x.json")])
    assert exc.value.code == 2
    assert "unknown sim gap preset 'bogus'" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()
