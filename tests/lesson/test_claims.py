"""The claims command's parts that need no training: the overshoot definition, the table, the
verdicts and the figures from synthetic runs, the greedy trace."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from pixelreach.lesson import claims, claims_report
from pixelreach.sac import SACAgent, SACConfig
from pixelreach.training.episodes import play_greedy
from tests.sac.point_env import PointGoalEnv


@pytest.mark.parametrize(
    "distances, expected",
    [
        ([0.5, 0.2, 0.04, 0.02, 0.03], 0.02),  # within 0.05 at step 2: wobbles 0.04 -> 0.02
        ([0.5, 0.04, 0.3, 0.1], 0.26),  # flies through: 0.3 past the 0.04 where it arrived
        ([0.5, 0.2, 0.1, 0.3], 0.2),  # never within: from the closest approach, 0.1
        ([0.5, 0.4, 0.3], 0.0),  # still approaching at the end
    ],
)
def test_overshoot_definition(distances, expected):
    assert claims.overshoot(distances, 0.05) == pytest.approx(expected)


def run(mode: str, seed: int, reach: float, e95, overshoot: float, speed: float, hits: float):
    rng = np.random.default_rng(seed)
    wins = list(rng.random(120) < np.linspace(0.1, reach, 120))
    return {
        "mode": mode,
        "seed": seed,
        "reach_last100": reach,
        "episodes_to_95": e95,
        "final_distance_last100": 0.02,
        "max_tip_speed_last100": speed,
        "greedy_reached": 1.0 if reach > 0.5 else 0.2,
        "overshoot": overshoot,
        "greedy_max_tip_speed": speed,
        "joint_limit_hits": hits,
        "wall_seconds": 100.0,
        "goal_tolerance": 0.05,
        "wins": wins,
        "distance_traces": [list(np.linspace(0.6, 0.01, 40))] * 3,
    }


def synthetic(misshaped_overshoot: float) -> list[dict]:
    out = []
    for seed in range(3):
        out += [
            run("sparse", seed, 0.1, None, 0.0, 0.5, 0.0),
            run("shaped", seed, 0.99, 150, 0.01, 0.8, 6.0),
            run("misshaped", seed, 0.7, None, misshaped_overshoot, 2.0, 8.0),
            run("potential", seed, 0.98, 180, 0.01, 0.8, 5.0),
            run("shaped+energy", seed, 0.97, 200, 0.01, 0.5, 0.0),
        ]
    return out + [{"mode": "sparse", "seed": 9, "error": "boom"}]


def test_report_writes_table_figures_and_verdicts(tmp_path):
    meta = {"seeds": 3, "episodes": 120, "jobs": 2, "overrides": [], "total_wall_seconds": 1.0}
    done = claims_report.report(synthetic(0.2), meta, tmp_path)
    verdict = {c["claim"]: c["verdict"] for c in done["claims"]}
    assert list(verdict.values()) == ["held"] * 5
    with open(tmp_path / "claims.csv") as f:
        rows = {r["mode"]: r for r in csv.DictReader(f)}
    assert set(rows) == {"sparse", "shaped", "misshaped", "potential", "shaped+energy"}
    assert rows["sparse"]["failed"] == "1"
    md = (tmp_path / "claims.md").read_text()
    assert "| misshaped | 3 |" in md and "**sparse barely trains: held.**" in md
    assert json.loads((tmp_path / "claims.json").read_text())["table"]["shaped"]["runs"] == 3
    for png in ("reach_rate.png", "distance.png"):
        assert (tmp_path / png).stat().st_size > 5000


def test_a_claim_that_fails_says_why(tmp_path):
    table = claims_report.summarise(synthetic(0.015))
    text = {c["claim"]: c for c in claims_report.verdicts(table)}
    miss = text["mis-shaped flies at the target and overshoots"]
    assert miss["verdict"] == "did not hold"
    assert "0.015 m (mis-shaped) vs 0.010 m (shaped)" in miss["text"] and "brake" in miss["text"]
    assert table["sparse"]["episodes_to_95"] == float("inf")  # never got there


class Reporting(PointGoalEnv):
    """The test env with the info keys play_greedy reads."""

    def reset(self, **kw):
        obs, _ = super().reset(**kw)
        return obs, {"distance": self.distance}

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        done = terminated or truncated
        outcome = ("win" if terminated else "timeout") if done else None
        return (
            obs,
            reward,
            terminated,
            truncated,
            info | {"outcome": outcome, "tip_speed": 0.0, "step": self.t},
        )


def test_greedy_episode_keeps_a_trace_of_info_keys():
    env = Reporting()
    agent = SACAgent(env.observation_space, env.action_space, SACConfig(hidden_sizes=(8,)))
    played = play_greedy(env, agent, seed=0, trace=("distance", "absent"))
    assert len(played.trace) == played.length + 1  # the reset, then every step
    assert all(set(step) == {"distance"} for step in played.trace)
    assert played.trace[-1]["distance"] == pytest.approx(played.final_distance)


def test_reuse_replays_a_finished_run_without_training(tmp_path, monkeypatch):
    run_dir = tmp_path / "runs" / "shaped_seed3"
    run_dir.mkdir(parents=True)
    keys = ("accuracy_last100", "episodes_to_95", "final_distance_last100")
    results = {"episodes": 2, "steps": 60, "wall_seconds": 1.0, "max_tip_speed_last100": 0.5}
    (run_dir / "results.json").write_text(json.dumps(results | dict.fromkeys(keys, 0.5)))
    (run_dir / "episodes.csv").write_text("episode,outcome\n1,timeout\n2,win\n")

    def no_training(*a, **kw):
        raise AssertionError("trained again")

    monkeypatch.setattr(claims.subprocess, "run", no_training)
    monkeypatch.setattr(claims, "greedy_traces", lambda run_dir, n: {"overshoot": 0.0})
    args = {"out": str(tmp_path), "episodes": 2, "eval_episodes": 1, "extra": [], "reuse": True}
    got = claims.run_one("shaped", [], 3, args)
    assert got["wins"] == [False, True] and got["steps"] == 60 and got["overshoot"] == 0.0
