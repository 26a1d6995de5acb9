"""The SAC benchmark's held-out evaluation (the figures themselves are never asserted)."""

import pytest

from pixelreach.tools import bench_sac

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
        return bench_sac.GreedySB3(played[-1])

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
