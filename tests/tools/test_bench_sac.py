"""The SAC benchmark's held-out evaluation (the figures themselves are never asserted)."""

import pytest

from pixelreach.tools import bench_sac, peers

TINY = [
    "train.episodes=1",
    "env.max_steps=15",
    "agent.learning_starts=5",
    "agent.batch_size=4",
    "agent.hidden_sizes=[8]",
]


class Replaying:
    """An SB3-like model (predict) that plays a pixelreach agent's greedy actions."""

    def __init__(self, agent):
        self.agent, self.deterministic = agent, []

    def predict(self, obs, deterministic=False):
        self.deterministic.append(deterministic)
        return self.agent.act(obs, greedy=True), None


def test_both_sides_are_scored_on_the_same_heldout_episodes(tmp_path, monkeypatch):
    monkeypatch.setattr(bench_sac, "EVAL_EPISODES", 3)
    cfg = bench_sac.compose([*TINY, "train.video_episodes=0", "train.progress=false"])
    ours = bench_sac.run_ours(cfg, tmp_path)
    assert ours["steps"] == 15 and 0.0 <= ours["eval_reach_rate"] <= 1.0

    played = []

    def replaying(env):
        agent = bench_sac.trained_agent(cfg, env, tmp_path)
        assert agent.updates > 0  # the checkpoint's learned agent, not a fresh one
        played.append(Replaying(agent))
        return peers.GreedySB3(played[-1])

    # SB3's side of the evaluation, driving our agent: the same goals, resets and score
    assert bench_sac.heldout(cfg, replaying) == ours["eval_reach_rate"]
    (model,) = played
    assert len(model.deterministic) >= 3 and all(model.deterministic)


def test_reach_rate_counts_the_last_window():
    assert bench_sac.reach_rate([]) is None
    wins = ["loss"] * 50 + ["win"] * 100
    assert bench_sac.reach_rate(wins) == pytest.approx(1.0)


def test_a_bad_override_is_one_line_and_writes_nothing(tmp_path, capsys):
    from pixelreach.tools.bench import main

    out = tmp_path / "bench" / "sac.json"
    with pytest.raises(SystemExit) as exit_:
        main(["sac", "--out", str(out), "agent.gama=0.5"])
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(err) == 1 and "agent.gama" in err[0], err
    assert not out.parent.exists()


def test_table_writes_a_row_per_seed_and_the_medians_in_the_committed_tables_columns():
    import json

    from docsgen import tables
    from pixelreach.tools.table_data import render_rows

    def side(sps, cpu, reach, held, episodes):
        return {
            "steps_per_second": sps,
            "steps_per_cpu_second": cpu,
            "steps": 12175,
            "reach_rate_last100": reach,
            "eval_reach_rate": held,
            "episodes": episodes,
        }

    runs = [
        {
            "seed": 0,
            "ours": side(84.2, 90.0, 0.87, 0.87, 300),
            "sb3": side(35.0, 37.0, 0.99, 0.88, 358),
        }
    ]
    summary = {
        "ours": runs[0]["ours"],
        "sb3": runs[0]["sb3"],
        "speedup_median": 2.41,
        "cpu_speedup_median": 2.43,
    }
    settings = {"seeds": [0], "episodes_ours": 300, "overrides": ["+experiment=reach_sac"]}
    report = {"runs": runs, "summary": summary, "when": "2026-12-21", "settings": settings}
    data = bench_sac.docs_table(report)
    committed = json.loads((tables.DATA / "sac-sb3.json").read_text())
    assert data["columns"] == committed["columns"]  # the docs table keeps its shape
    lines = render_rows(data).splitlines()
    assert lines[2] == "| 0 | 12,175 | 84 | 35 | 2.41× | 2.43× | 0.87 / 0.88 | 0.87 / 0.99 | 358 |"
    assert lines[3].startswith("| **median** |  | **84** | **35** | **2.41×** | **2.43×** |")
