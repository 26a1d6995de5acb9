"""One job directory of a sweep (or any run directory), as the study reads it: what its command
line named, what it ran with, how it ended, and its episodes' wins."""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from pixelreach.training.sweep import NOT_STARTED, REFUSED


@dataclass
class Job:
    path: Path
    overrides: dict[str, str]
    status: str  # finished | failed | unfinished | not started
    results: dict | None = None
    error: str | None = None
    wins: list[bool] = field(default_factory=list)

    recorded: tuple[dict, dict] | None = field(default=None, repr=False)  # read on first use

    def value(self, key: str) -> str:
        """``key`` as the command line named it, or else as the job ran with it (its config
        group's choice, or its config's value): runs of other commands can then be grouped
        together, a preset's run that named no ``cameras`` with one that named its default."""
        if key in self.overrides:
            text = self.overrides[key]
            return spelled(_parsed(text), text)
        return composed_value(*self._recorded(), key)

    def ran_with(self, leave_out: tuple[str, ...]) -> str | None:
        """The config it ran with (.hydra/config.yaml) less the dotted ``leave_out`` keys and
        what lies under them, as one comparable string; None where it recorded none."""
        config = self._recorded()[1]
        if not config:
            return None
        under = tuple(f"{key}." for key in leave_out)
        kept = {k: v for k, v in _leaves(config) if k not in leave_out and not k.startswith(under)}
        return json.dumps(kept, sort_keys=True, default=str)

    def _recorded(self) -> tuple[dict, dict]:
        if self.recorded is None:
            self.recorded = recorded_config(self.path)
        return self.recorded


def _leaves(node: dict, prefix: str = ""):
    """(dotted key, value) for every leaf of a nested config."""
    for key, value in node.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


@functools.cache  # ~1 ms a parse, and a study reads each override several times
def _parsed(text: str):
    """An override's value as Hydra reads it (5000 an int, 1e-3 a float, on a string)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        return OverridesParser.create().parse_override(f"key={text}").value()
    except HydraException:
        return text


def spelled(value, text: str | None = None) -> str:
    """One spelling for one value, however it was given: as a command line writes it (true,
    null, [0.9,1.3]), numbers without a float's trailing .0 (agent.eps_decay=5000 named, 5000.0
    recorded), anything else as ``text`` or str()."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)) and math.isfinite(value):
        return str(int(value)) if float(value).is_integer() else repr(float(value))
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(spelled(v) for v in value) + "]"
    return str(value) if text is None else text


def recorded_config(run_dir: Path) -> tuple[dict, dict]:
    """The config group choices (.hydra/hydra.yaml) and the config (.hydra/config.yaml) that a
    run ran with; empty where it recorded none."""
    hydra_file, config_file = run_dir / ".hydra" / "hydra.yaml", run_dir / ".hydra" / "config.yaml"
    hydra = yaml.safe_load(hydra_file.read_text()) if hydra_file.is_file() else None
    runtime = ((hydra or {}).get("hydra") or {}).get("runtime") or {}
    choices = runtime.get("choices") or {}
    config = yaml.safe_load(config_file.read_text()) if config_file.is_file() else None
    return choices, config or {}


def composed_value(choices: dict, config: dict, key: str) -> str:
    """``key``'s group choice, or its dotted value in the config; "" where neither has it."""
    if key in choices:
        return str(choices[key])
    node = config
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return ""
        node = node[part]
    return spelled(node)


def read_job(path: Path) -> Job:
    overrides_file = path / ".hydra" / "overrides.yaml"
    overrides = {}
    if overrides_file.is_file():
        for item in yaml.safe_load(overrides_file.read_text()) or []:
            key, _, value = item.partition("=")
            overrides[key.lstrip("+~")] = value
    failed, results = path / "failed.json", path / "results.json"
    # a resume may have finished it since; a refused resume of a finished run changed nothing
    if failed.is_file() and not _newer(results, failed):
        failure = json.loads(failed.read_text())
        if not (results.is_file() and failure.get("exit_code") == REFUSED):
            return Job(path, overrides, "failed", error=failure.get("error", "unknown error"))
    if (path / NOT_STARTED).is_file():
        return Job(path, overrides, "not started", error="the sweep was stopped first")
    if results.is_file():
        results = json.loads((path / "results.json").read_text())
        return Job(path, overrides, "finished", results=results, wins=episode_wins(path))
    started = any(path.glob("events.out.tfevents.*"))
    return Job(path, overrides, "unfinished" if started else "not started")


def _newer(a: Path, b: Path) -> bool:
    return a.is_file() and a.stat().st_mtime_ns >= b.stat().st_mtime_ns


def episode_wins(run_dir: Path) -> list[bool]:
    """Per-episode success, from the cumulative win counter in the TensorBoard events."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(run_dir), size_guidance={"scalars": 0}).Reload()
    if "episode/outcome_win" not in events.Tags()["scalars"]:
        return []
    counts = {e.step: e.value for e in events.Scalars("episode/outcome_win")}
    series = np.array([counts[s] for s in sorted(counts)])
    return list(np.diff(np.concatenate([[0.0], series])) > 0.5)
