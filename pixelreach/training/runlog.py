"""TensorBoard output of a run: the report's curves, the hyperparameters, greedy frame strips."""

from __future__ import annotations

import io
import threading
from pathlib import Path

import numpy as np
from tensorboard.backend.event_processing.event_file_loader import RawEventFileLoader
from tensorboard.compat.proto import event_pb2
from tensorboard.plugins.hparams.api_pb2 import DataType
from tensorboard.plugins.hparams.plugin_data_pb2 import HParamsPluginData
from tensorboard.summary.writer.record_writer import RecordWriter
from torch.utils.tensorboard import SummaryWriter
from torch.utils.tensorboard.summary import hparams

from pixelreach.env.rewards import OUTCOMES
from pixelreach.training.files import write_bytes

METRICS = ("accuracy/last100", "accuracy/cumulative", "accuracy/ma50")
# Every curve is logged against the episode (its own tag) and against the global agent step
# (the same tag under by_step/), the x axis of step-based libraries such as Stable-Baselines3.
# Both go to one event file, so one run directory is one TensorBoard run. TensorBoard's own
# purge (a step past which a resume drops what a killed run wrote) counts one step for a whole
# run, and episodes and agent steps count apart: prune drops each curve's orphans on its axis.
BY_STEP = "by_step/"
LEGACY_BY_STEP = "by_step"  # where runs of earlier versions wrote the step curves


def _quiet_writer_errors(args) -> None:
    """TensorBoard writes its events from a thread of its own. A write error there (a full disk)
    is the run's own, which the run reports in one line when its checkpoint fails too; the
    thread's traceback would only repeat it. Every other thread's exception is printed."""
    if type(args.thread).__name__ == "_AsyncWriterThread" and issubclass(args.exc_type, OSError):
        return
    _PRINTED(args)


_PRINTED = threading.excepthook


class RunLog:
    def __init__(self, run_dir: Path, resumed_at: tuple[int, int] | None = None):
        threading.excepthook = _quiet_writer_errors
        # A resume at (episode, agent step) first drops the events a killed run wrote after
        # its last checkpoint.
        if resumed_at is not None:
            prune(run_dir, *resumed_at)
            prune(run_dir / LEGACY_BY_STEP, *resumed_at)
        self.writer = SummaryWriter(str(run_dir))

    def hyperparameters(self, flat: dict) -> None:
        """Through the hparams plugin, attached to this run's own scalars (no extra sub-run).

        Numbers, strings and booleans keep their type; a list is shown as its text; a null
        (the plugin has no such value) is left out, so it never reads as the string 'None'."""
        clean = {
            k: v if isinstance(v, (int, float, str, bool)) else str(v)
            for k, v in flat.items()
            if v is not None
        }
        experiment, start, end = hparams(clean, {m: 0.0 for m in METRICS})
        _booleans_as_booleans(experiment, start, clean)
        for summary in (experiment, start, end):
            self.writer.file_writer.add_summary(summary)

    def episode(self, n: int, summary: dict, counts: dict, stats: dict, step: int) -> None:
        """Episode ``n``'s figures, ending at agent step ``step``."""

        def scalar(tag: str, value) -> None:
            self.writer.add_scalar(tag, value, n)
            self.writer.add_scalar(BY_STEP + tag, value, step)

        scalar("accuracy/last100", summary["accuracy_last100"])
        scalar("accuracy/cumulative", summary["accuracy_cumulative"])
        scalar("accuracy/ma50", summary["accuracy_ma50"])
        if summary.get("accuracy_original") is not None:
            scalar("accuracy/original", summary["accuracy_original"])
        for name in OUTCOMES:
            scalar(f"episode/outcome_{name}", counts.get(name, 0))
        for tag, key in (
            ("episode/return", "return"),
            ("episode/length", "length"),
            ("episode/final_distance", "final_distance"),
            ("episode/max_tip_speed", "max_tip_speed"),
            ("train/exploration", "exploration"),
            ("train/loss", "loss"),
            ("train/q_mean", "q_mean"),
        ):
            if stats.get(key) is not None:
                scalar(tag, stats[key])
        for key, value in stats.get("extras", {}).items():  # actor_loss, alpha, entropy
            scalar(f"train/{key}", value)

    def evaluation(self, n: int, figures: dict[str, float], step: int) -> None:
        """A held-out evaluation after episode ``n`` (agent step ``step``): eval/reach_rate,
        eval/level, ..."""
        for key, value in figures.items():
            self.writer.add_scalar(f"eval/{key}", value, n)
            self.writer.add_scalar(f"{BY_STEP}eval/{key}", value, step)

    def frames(self, tag: str, strip: np.ndarray, step: int) -> None:
        self.writer.add_image(tag, strip, step, dataformats="HWC")

    def close(self) -> None:
        self.writer.flush()
        self.writer.close()


def prune(run_dir: Path, episode: int, agent_step: int) -> None:
    """Drop from ``run_dir``'s event files what a run wrote past episode ``episode`` (a by_step/
    curve: past agent step ``agent_step``), each file rewritten atomically where it changes."""
    for path in sorted(run_dir.glob("events.out.tfevents.*")):
        kept, dropped = [], False
        for raw in RawEventFileLoader(str(path)).Load():
            event = event_pb2.Event.FromString(raw)
            tags = [value.tag for value in event.summary.value]
            steps = bool(tags) and all(tag.startswith(BY_STEP) for tag in tags)
            if event.HasField("summary") and event.step > (agent_step if steps else episode):
                dropped = True
            else:
                kept.append(raw)
        if dropped:
            out = io.BytesIO()
            records = RecordWriter(out)
            for raw in kept:
                records.write(raw)
            write_bytes(out.getvalue(), path)


def _booleans_as_booleans(experiment, start, values: dict) -> None:
    """torch files a bool as a number (bool is an int to isinstance); the plugin has booleans."""
    flags = {k: v for k, v in values.items() if isinstance(v, bool)}
    exp_meta, start_meta = experiment.value[0].metadata, start.value[0].metadata
    data = HParamsPluginData.FromString(exp_meta.plugin_data.content)
    for info in data.experiment.hparam_infos:
        if info.name in flags:
            info.type = DataType.DATA_TYPE_BOOL
    exp_meta.plugin_data.content = data.SerializeToString()
    data = HParamsPluginData.FromString(start_meta.plugin_data.content)
    for key, value in flags.items():
        data.session_start_info.hparams[key].bool_value = value
    start_meta.plugin_data.content = data.SerializeToString()
