"""What train.py's overrides are checked for before Hydra reads them, in one line each where
Hydra's own message spans several: their grammar, the config they compose (a type, a group
option, a key under a null node), and for a sweep each value it lists and the job folders it
would make. ``HYDRA_FULL_ERROR=1`` leaves them to Hydra (training/preflight.py)."""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

from hydra import compose, initialize_config_module
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf

from pixelreach.training.config import UNKNOWN, Config, structured


class Refused(Exception):
    """The command cannot run; the message is the one line to print."""


def parse(overrides: list[str]) -> list:
    """Hydra's parse of the overrides, or Refused naming the one it cannot read."""
    parser = OverridesParser.create()
    for override in overrides:
        try:
            parser.parse_overrides([override])
        except HydraException as err:
            reason = str(err).splitlines()[0].strip() if str(err).strip() else "unreadable"
            fix = "key=value; quote a value with spaces or brackets, 'like this'"
            key, _, value = override.partition("=")
            if any(c in value for c in "=,+ []{}()") and not value.startswith(("'", '"')):
                # a Hydra job folder's name holds = , and +: quoted, it is one value
                fix = f"key=value; quote a value holding = , + spaces or brackets: {key}='{value}'"
            if "=" not in override:
                key = override.lstrip("+~")
                fix = f"key=value, e.g. {key}=<value> (python train.py --cfg job shows them)"
            raise Refused(f"bad override {override!r}: {reason}; an override is {fix}") from None
    return parser.parse_overrides(overrides)


def check_sweep(overrides: list[str], parsed: list) -> None:
    """Each value a sweep lists composes (its type, its group option), with the other sweeps
    at their first value: one Hydra cannot merge is refused before any job starts, naming the
    value and the sweep. A value out of its bound is left to its job, which fails alone and
    is summarised with the sweep."""
    lists = {}
    for o in parsed:
        if o.is_sweep_override() and not o.is_interval_sweep():  # an interval: Optuna's draws
            lists[o.input_line] = [f"{o.get_key_element()}={v}" for v in o.sweep_string_iterator()]
    first = [lists[o][0] if o in lists else o for o in overrides]
    total = math.prod(len(c) for c in lists.values())
    for line, choices in lists.items():
        at = overrides.index(line)
        for choice in choices:
            job = [*first[:at], choice, *first[at + 1 :]]
            try:
                cfg = composed(job)
            except Refused as err:
                raise Refused(f"{err} (a value of the sweep {line})") from None
            check_job_dir(cfg, job, total)


def check_job_dir(cfg: DictConfig, job: list[str], jobs: int) -> None:
    """A sweep job's folder name (its number, then its overrides) fits the filesystem."""
    sweep = cfg.hydra.sweep
    if "override_dirname" not in OmegaConf.to_container(sweep, resolve=False)["subdir"]:
        return  # a folder name of the user's own pattern
    named = cfg.hydra.job.config.override_dirname
    keys = [o.partition("=")[0].lstrip("+~") for o in job]
    kept = sorted(
        o
        for o, k in zip(job, keys, strict=True)
        if k not in named.exclude_keys and not k.startswith(("hydra.", "hydra/"))
    )
    name = f"{jobs - 1}_" + named.item_sep.join(kept).replace("=", named.kv_sep)
    parent = Path(str(sweep.dir)).expanduser().resolve()
    existing = next(p for p in [parent, *parent.parents] if p.exists())
    try:
        limit = os.pathconf(existing, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    if len(name.encode()) > limit:
        raise Refused(
            f"bad config: a job of this sweep would be a folder named {name[:60]}... of "
            f"{len(name.encode())} bytes, over the filesystem's {limit}: shorten the swept "
            "values, or name the jobs by number (hydra.sweep.subdir=${hydra.job.num})"
        )


def composed(overrides: list[str]) -> DictConfig:
    try:
        with initialize_config_module("pixelreach.conf", version_base="1.3"):
            return compose("config", overrides=overrides, return_hydra_config=True)
    except HydraException as err:
        unknown = re.search(r"Could not override '([^']+)'\. Key '[^']+' not in", one_line(err))
        if unknown:  # a key the chosen agent lacks (another agent's, or a typo)
            key = unknown.group(1)
            given = (o.partition("=")[2] for o in overrides if o.lstrip("+").startswith(f"{key}="))
            value = next(given, None)
            if value is not None:  # else a preset names it: Hydra's own message says which
                raise Refused(f"bad config: {key}={value} {UNKNOWN}") from None
        raise Refused(f"bad config: {one_line(err)}") from None
    except AssertionError:  # OmegaConf's, for a key set under a node that is null
        raise Refused(f"bad config: {under_null(overrides)}") from None


def under_null(overrides: list[str]) -> str:
    """The override that sets a key of an optional node left null (env.camera2.fov= without
    env.camera2), as ``key=value <why>``."""
    for override in overrides:
        key, _, value = override.lstrip("+~").partition("=")
        parts = key.split(".")
        for i in range(1, len(parts)):
            parent = ".".join(parts[:i])
            if OmegaConf.select(structured(Config), parent, default=0) is None:
                return (
                    f"{key}={value} is a key of {parent}, which is null here: set "
                    f"{parent}={{}} (its defaults) or a preset that sets it, then its keys"
                )
    return "an override sets a key under a node that is null"


def one_line(err: BaseException) -> str:
    """Hydra's message and its cause, without the search path and the indented details."""
    lines = []
    for part in (err, err.__cause__):
        for line in str(part or "").splitlines():
            if line.startswith("Config search path"):
                break
            if line.strip() and not line.startswith("    ") and "To append" not in line:
                lines.append(line.strip())
    return " ".join(lines)
