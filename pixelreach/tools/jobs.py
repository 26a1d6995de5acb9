"""One job directory of a sweep (or any run directory), as the study reads it: what its command
line named, what it ran with, how it ended, and its episodes' wins.

Every file of a job is read here, through :func:`load`: a damaged one (truncated, not the JSON
or YAML it should be, not the object or list it should hold) makes its job "damaged", with one
line naming the path and the fault, and the study summarises the other jobs."""

from __future__ import annotations

import csv
import functools
import io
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
    status: str  # finished | failed | unfinished | not started | damaged
    results: dict | None = None
    error: str | None = None
    wins: list[bool] = field(default_factory=list)
    evaluated: dict | None = None  # evaluate.py's eval_clean.json, where it was run on the job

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


class Damaged(Exception):
    """A job's file that cannot be read as what it should hold: the message is one line that
    names the path and the fault."""


def load(path: Path, kind: type = dict):
    """A JSON (.json) or YAML file's content, which must be a ``kind`` (an empty YAML file is an
    empty one); Damaged otherwise."""
    try:
        text = path.read_text()
        data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except json.JSONDecodeError as err:
        raise Damaged(
            f"{path}: not JSON ({err.msg}, line {err.lineno} column {err.colno})"
        ) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f", line {mark.line + 1} column {mark.column + 1}" if mark else ""
        raise Damaged(
            f"{path}: not YAML ({getattr(err, 'problem', None) or 'unreadable'}{where})"
        ) from None
    except (OSError, UnicodeDecodeError) as err:
        raise Damaged(f"{path}: cannot be read ({err})") from None
    if data is None and path.suffix != ".json":
        data = kind()
    if not isinstance(data, kind):
        what = {dict: "an object (a mapping)", list: "a list"}.get(kind, kind.__name__)
        held = f"a {type(data).__name__}, {str(data)[:40]!r}"
        raise Damaged(f"{path}: not {what} but {held}")
    return data


def recorded_config(run_dir: Path) -> tuple[dict, dict]:
    """The config group choices (.hydra/hydra.yaml) and the config (.hydra/config.yaml) that a
    run ran with; empty where it recorded none."""
    hydra_file, config_file = run_dir / ".hydra" / "hydra.yaml", run_dir / ".hydra" / "config.yaml"
    hydra = load(hydra_file) if hydra_file.is_file() else {}
    runtime = (hydra.get("hydra") or {}).get("runtime") or {}
    config = load(config_file) if config_file.is_file() else {}
    return runtime.get("choices") or {}, config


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
    """The job in ``path``; "damaged", its error the one line, where a file of it is."""
    try:
        return _read_job(path)
    except Damaged as err:
        return Job(path, {}, "damaged", error=str(err), recorded=({}, {}))


def _read_job(path: Path) -> Job:
    overrides_file = path / ".hydra" / "overrides.yaml"
    overrides = {}
    if overrides_file.is_file():
        for item in load(overrides_file, list):
            if not isinstance(item, str):
                raise Damaged(f"{overrides_file}: holds {item!r}, not an override (key=value)")
            key, _, value = item.partition("=")
            overrides[key.lstrip("+~")] = value
    recorded = recorded_config(path)  # read now, for every job: a damaged one is its fault
    failed, results = path / "failed.json", path / "results.json"
    # a resume may have finished it since; a refused resume of a finished run changed nothing
    if failed.is_file() and not _newer(results, failed):
        failure = load(failed)
        if not (results.is_file() and failure.get("exit_code") == REFUSED):
            error = failure.get("error", "unknown error")
            return Job(path, overrides, "failed", error=error, recorded=recorded)
    if (path / NOT_STARTED).is_file():
        stopped = "the sweep was stopped first"
        return Job(path, overrides, "not started", error=stopped, recorded=recorded)
    if results.is_file():
        results = load(path / "results.json")
        accuracy = results.get("accuracy_last100")
        if not isinstance(accuracy, (int, float)) or isinstance(accuracy, bool):
            raise Damaged(f"{path / 'results.json'}: no accuracy_last100 number")
        check_episodes(path / "episodes.csv", results.get("episodes"))
        evaluated = path / "eval_clean.json"
        evaluated = load(evaluated) if evaluated.is_file() else None
        if evaluated is not None and not {"reach_rate", "episodes"} <= set(evaluated):
            raise Damaged(f"{path / 'eval_clean.json'}: no reach_rate and episodes")
        return Job(
            path,
            overrides,
            "finished",
            results=results,
            wins=episode_wins(path),
            evaluated=evaluated,
            recorded=recorded,
        )
    started = any(path.glob("events.out.tfevents.*"))
    return Job(path, overrides, "unfinished" if started else "not started", recorded=recorded)


def check_episodes(path: Path, episodes) -> None:
    """Damaged where a finished job's episodes.csv (if it has one) is not whole: a row cut
    short, no newline at its end, or fewer rows than results.json's episodes."""
    if not path.is_file():
        return  # a job of a version before it, or one made by hand
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as err:
        raise Damaged(f"{path}: cannot be read ({err})") from None
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or not text.endswith("\n"):
        raise Damaged(f"{path}: truncated (it does not end in a whole row)")
    width = len(rows[0])
    short = next((i for i, row in enumerate(rows[1:], 1) if len(row) != width), None)
    if short is not None:
        held = len(rows[short])
        raise Damaged(f"{path}: truncated (row {short} holds {held} of its {width} columns)")
    if isinstance(episodes, int) and len(rows) - 1 < episodes:
        raise Damaged(
            f"{path}: truncated ({len(rows) - 1} rows where results.json counts {episodes} "
            "episodes)"
        )


def _newer(a: Path, b: Path) -> bool:
    return a.is_file() and a.stat().st_mtime_ns >= b.stat().st_mtime_ns


def episode_wins(run_dir: Path) -> list[bool]:
    """Per-episode success, from the cumulative win counter in the TensorBoard events."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    try:
        events = EventAccumulator(str(run_dir), size_guidance={"scalars": 0}).Reload()
    except Exception as err:  # whatever tensorboard raises on a damaged file: this job's fault
        raise Damaged(f"{run_dir}: events unreadable ({type(err).__name__}: {err})") from None
    if "episode/outcome_win" not in events.Tags()["scalars"]:
        return []
    counts = {e.step: e.value for e in events.Scalars("episode/outcome_win")}
    series = np.array([counts[s] for s in sorted(counts)])
    return list(np.diff(np.concatenate([[0.0], series])) > 0.5)
