"""TensorBoard output of a run: the report's curves, the hyperparameters, greedy frame strips."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from torch.utils.tensorboard import SummaryWriter
from torch.utils.tensorboard.summary import hparams

from pixelreach.env.rewards import OUTCOMES

METRICS = ("accuracy/last100", "accuracy/cumulative", "accuracy/ma50")


class RunLog:
    def __init__(self, run_dir: Path, purge_step: int | None = None):
        # purge_step drops events a killed run wrote after its last checkpoint.
        self.writer = SummaryWriter(str(run_dir), purge_step=purge_step)

    def hyperparameters(self, flat: dict) -> None:
        """Through the hparams plugin, attached to this run's own scalars (no extra sub-run)."""
        clean = {
            k: v if isinstance(v, (int, float, str, bool)) else str(v) for k, v in flat.items()
        }
        for summary in hparams(clean, {m: 0.0 for m in METRICS}):
            self.writer.file_writer.add_summary(summary)

    def episode(self, n: int, summary: dict, counts: dict, stats: dict) -> None:
        w = self.writer
        w.add_scalar("accuracy/last100", summary["accuracy_last100"], n)
        w.add_scalar("accuracy/cumulative", summary["accuracy_cumulative"], n)
        w.add_scalar("accuracy/ma50", summary["accuracy_ma50"], n)
        if summary.get("accuracy_original") is not None:
            w.add_scalar("accuracy/original", summary["accuracy_original"], n)
        for name in OUTCOMES:
            w.add_scalar(f"episode/outcome_{name}", counts.get(name, 0), n)
        for tag, key in (
            ("episode/return", "return"),
            ("episode/length", "length"),
            ("episode/final_distance", "final_distance"),
            ("episode/max_tip_speed", "max_tip_speed"),
            ("train/epsilon", "epsilon"),
            ("train/exploration", "exploration"),
            ("train/loss", "loss"),
            ("train/q_mean", "q_mean"),
        ):
            if stats.get(key) is not None:
                w.add_scalar(tag, stats[key], n)
        for key, value in stats.get("extras", {}).items():  # actor_loss, alpha, entropy
            w.add_scalar(f"train/{key}", value, n)

    def evaluation(self, n: int, figures: dict[str, float]) -> None:
        """A held-out evaluation after episode ``n``: eval/reach_rate, eval/level, ..."""
        for key, value in figures.items():
            self.writer.add_scalar(f"eval/{key}", value, n)

    def frames(self, tag: str, strip: np.ndarray, step: int) -> None:
        self.writer.add_image(tag, strip, step, dataformats="HWC")

    def close(self) -> None:
        self.writer.flush()
        self.writer.close()
