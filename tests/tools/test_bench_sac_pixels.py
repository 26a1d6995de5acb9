"""The pixel SAC benchmark's arms, its SB3 frame stack and its table (figures never asserted)."""

import numpy as np
import pytest

from pixelreach.tools import bench_sac_pixels, peers
from pixelreach.training import heap

TINY = [
    "env.max_steps=6",
    "agent.learning_starts=4",
    "agent.batch_size=4",
    "agent.hidden_sizes=[8]",
    "agent.feature_dim=4",
    "train.eval_episodes=1",
]


class Recording:
    """An SB3-like model that records the observations it is asked about."""

    def __init__(self):
        self.seen = []

    def predict(self, obs, deterministic=False):
        self.seen.append(obs.copy())
        return np.zeros(2, np.float32), None


def test_the_sb3_side_stacks_frames_as_vecframestack_does():
    model = Recording()
    policy = peers.StackedSB3(model, 3)
    a, b = np.full((2, 2, 3), 7, np.uint8), np.full((2, 2, 3), 9, np.uint8)
    policy.begin_greedy_episode()
    policy.act(a)
    policy.act(b)
    first, second = model.seen
    assert first.shape == (2, 2, 9) and np.all(first[..., :6] == 0) and np.all(first[..., 6:] == 7)
    assert np.all(second[..., :3] == 0) and np.all(second[..., 3:6] == 7)
    assert np.all(second[..., 6:] == 9)
    policy.begin_greedy_episode()
    policy.act(b)
    assert np.all(model.seen[-1][..., :6] == 0)  # a new episode starts from zeros again


@pytest.mark.slow
def test_every_arm_runs_equal_steps_and_the_table_renders(monkeypatch):
    # SB3 is an optional extra: its arm is stood in for by ours, to render the table
    monkeypatch.setattr(bench_sac_pixels, "run_sb3", bench_sac_pixels.run_ours)
    report = bench_sac_pixels.bench_sac_pixels([0], 10, "reach_sac_pixels", TINY)
    (run,) = report["runs"]
    arms = [*bench_sac_pixels.ARMS, bench_sac_pixels.SB3]
    assert all(run[arm]["steps"] == 10 for arm in arms)
    assert run["state"]["act_seconds"] >= 0 and run["pixels"]["learn_seconds"] > 0
    table = bench_sac_pixels.docs_table(report)
    assert [row[0] for row in table["rows"]] == arms
    low, mid, high = report["summary"]["arms"]["pixels"]["steps_per_second"]
    assert table["rows"][1][2] == [mid, low, high]  # the median first, then the range
    assert "--steps 10 --preset reach_sac_pixels" in table["source"]
    # train.keep_heap (on by default) reaches the benchmark and its note, where malloc is glibc's
    kept = report["settings"]["keep_heap"]
    assert kept is heap.keep_freed_memory()
    assert bench_sac_pixels.heap_words(kept) in table["note"]
