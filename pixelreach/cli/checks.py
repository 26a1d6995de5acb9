"""What train.py's command line is checked for before Hydra runs, because Hydra creates the run
directory, .hydra/ and train.log before the task function starts: a refused command leaves
nothing behind, not even an empty directory, and does not touch the directory it named. Each
refusal is one line and exit 2 where Hydra's own spans several (``HYDRA_FULL_ERROR=1`` leaves
them to Hydra): the overrides' grammar, the config they compose (a type, a group option, a key
under a null node), a sweep's every value and job folder; for one run (no ``-m``) the validated
config, the run directory and any ``train.resume`` target, then the directory is created,
locked and pinned on the command line so that Hydra uses exactly that one. Hydra's flags are
read by Hydra's own parser: under --cfg, --info, --help and -m the overrides are checked the
same way (the printing flags make no directory), and evaluate.py's check shares the parts.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import sys
from argparse import Namespace
from collections.abc import Callable, Iterable
from importlib import resources
from pathlib import Path

from hydra import compose, initialize_config_module
from hydra._internal.utils import get_args_parser
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf, open_dict

from pixelreach import checks
from pixelreach.agent import AGENTS
from pixelreach.cli import resume
from pixelreach.training import agents
from pixelreach.training.checkpoint import CheckpointError
from pixelreach.training.config import (
    Config,
    called_as,
    is_key,
    is_node,
    register,
    structured,
    unknown_key,
    validate,
)

ROOT = resources.files("pixelreach.conf")  # the config groups are its folders


class Refused(Exception):
    """The command cannot run; the message is the one line to print."""


class Done(Exception):
    """The command has nothing left to do but print this, exit 0: one line for a resume of a
    finished run, the run's own config for ``--cfg job`` of a resume."""


def refuse(err: Refused) -> None:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(2)


def hydra_args(argv: list[str], app: str = "train") -> Namespace:
    """``argv`` as Hydra will read it (its flags, and ``.overrides``), or Refused in one line
    where Hydra's parser would print its usage and the error."""
    parser = get_args_parser()

    def error(message: str) -> None:
        raise Refused(f"{message} ({called_as(app)} --help explains the command)")

    parser.error = error  # argparse's own prints the whole usage, then exits
    return parser.parse_args(argv)


# Flags under which Hydra reads another config or answers a query of its own: left to Hydra.
HYDRA_ONLY = (
    "shell_completion",
    "config_path",
    "config_name",
    "config_dir",
    "experimental_rerun",
)


def shows_only(args: Namespace) -> bool:
    """Hydra prints (help, the config, info) and runs nothing: no run directory is made."""
    return bool(args.help or args.hydra_help or args.cfg or args.info is not None)


def with_overrides(argv: list[str], overrides: list[str], new: list[str]) -> list[str]:
    """``argv`` with its ``overrides`` (one run of words to argparse) replaced by ``new``, the
    flags before and after them kept (``lr=0.1 --run``)."""
    n = len(overrides)
    at = next((i for i in range(len(argv) + 1) if argv[i : i + n] == overrides), len(argv))
    return [*argv[:at], *new, *argv[at + n :]]


def parse(overrides: list[str], app: str = "train") -> list:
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
                fix = f"key=value, e.g. {key}=<value> ({called_as(app)} --cfg job shows them)"
            raise Refused(f"bad override {override!r}: {reason}; an override is {fix}") from None
    return parser.parse_overrides(overrides)


def refuse_deletions(
    parsed: Iterable, options: Callable[[str], list[str] | None], is_node: Callable[[str], bool]
) -> None:
    """A ``~key`` override that deletes part of the config, refused: every key has a default
    and every node is read by the run (``~env`` would run on nothing the user chose, ``~agent``
    breaks the interpolations that follow it). ``options(key)`` lists a group's choices (None
    for a key), ``is_node(key)`` tells a node from a value. Hydra's own keys stay deletable."""
    for o in parsed:
        key = o.key_or_group
        if not o.is_delete() or key.split(".")[0].split("/")[0] == "hydra":
            continue
        choices = options(key)
        if choices is not None:
            hint = f"choose another option, {key}={'|'.join(choices)}"
        elif is_node(key):
            hint = f"set its keys, {key}.<key>=<value>"
        else:
            hint = f"set it, {key}=<value>"
        raise Refused(f"bad override {o.input_line}: a config key cannot be deleted; {hint}")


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
                raise Refused(f"bad config: {key}={value} {unknown_key(key)}") from None
        unlisted = re.search(r"Could not override '([^']+)'\. No match in the defaults", str(err))
        if unlisted and (ROOT / unlisted.group(1)).is_dir():  # experiment=debug, no +
            group = unlisted.group(1)
            line = next((o for o in overrides if o.startswith(f"{group}=")), f"{group}=<option>")
            raise Refused(
                f"bad override {line}: {group} is not in the defaults list, so it is added, "
                f"not overridden: +{line}"
            ) from None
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


def bad_agent_choice(argv: list[str]) -> str | None:
    """One line for an ``agent=<name>`` override naming no agent (Hydra's own is several)."""
    for arg in argv:
        key, sep, value = arg.partition("=")
        if sep and key.lstrip("+~") == "agent":
            for name in value.split(","):  # a -m sweep lists several
                if name not in AGENTS:
                    return f"agent={name!r} must be one of {', '.join(agents.kinds())}"
    return None


def prepare(argv: list[str]) -> list[str]:
    """``argv`` to hand to Hydra (with the run directory pinned), or Refused. Under every flag
    (``--cfg``, ``--info``, ``--help``, ``-m``) the overrides are checked as a run's are; the
    flags that print run nothing, so they get no run directory."""
    if os.environ.get("HYDRA_FULL_ERROR") == "1":
        return argv  # the way to Hydra's own messages, each with its full trace
    args = hydra_args(argv)
    if any(getattr(args, flag) for flag in HYDRA_ONLY):
        return argv  # another config, a completion query: Hydra's own checks
    overrides = list(args.overrides)
    parsed = parse(overrides)
    try:
        refuse_unknown_keys(parsed)
        refuse_empty_resume(parsed)
    except checks.ConfigError as err:
        raise Refused(f"bad config: {err}") from None
    if args.multirun:
        check_sweep(overrides, parsed)
        return argv  # each job validates itself and the sweep reports the failures
    # A resume takes only train.*, device and hydra.* from its command line: its other keys
    # are the run's own agent's (a SAC key), which the default agent's schema may lack.
    kept = resume.honoured(overrides)
    cfg = composed(kept) if any(o.key_or_group == "train.resume" for o in parsed) else None
    if cfg is None or not OmegaConf.select(cfg, "train.resume"):
        cfg = composed(overrides)  # a new run (train.resume=null is one)
    run_dir = Path(str(cfg.hydra.run.dir)).expanduser()
    typed = validated(cfg)
    if shows_only(args):
        if typed.train.resume:  # its keys are checked against its run's, as when it runs
            saved = resumed_config(typed, resume.named_train_keys(overrides))
            resumed_overrides(overrides, parsed, saved)
            if args.cfg == "job":  # what the resume trains: the run's config, not the defaults
                raise Done(OmegaConf.to_yaml(OmegaConf.structured(saved)).rstrip())
        return argv
    try:
        saved = check_run_dir(run_dir, typed, resume.named_train_keys(overrides))
    except OSError as err:  # a name too long, a folder that cannot be read
        raise Refused(cannot_use("hydra.run.dir", run_dir, err)) from None
    if saved is not None:  # a resume: the run's own config, but for what it takes from here
        kept = resumed_overrides(overrides, parsed, saved)  # a key it would not take: refused
        named = resume.named_train_keys(overrides)
        check_work_left(run_dir, typed.train.episodes if "episodes" in named else None, saved)
        argv, overrides = with_overrides(argv, overrides, kept), kept
    claim(run_dir)
    pin = f"hydra.run.dir={quote(str(run_dir.resolve()))}"
    return with_overrides(argv, overrides, [*overrides, pin])


def check_work_left(run_dir: Path, episodes: int | None, saved: Config) -> None:
    """Done, in one line, when a resume would train nothing: the run finished (its
    results.json) at or past the episodes it would now train to (``episodes``, else its own)."""
    target = saved.train.episodes if episodes is None else episodes
    try:
        done = json.loads((run_dir / "results.json").read_text()).get("episodes")
    except (OSError, ValueError, AttributeError):
        return  # not finished (or unreadable): the resume itself finds out
    if isinstance(done, int) and done >= target:
        raise Done(
            f"nothing to do: the run {run_dir} already has {done} episodes "
            f"(train.episodes={target}); raise train.episodes to train it further"
        )


def resumed_overrides(overrides: list[str], parsed: list, saved: Config) -> list[str]:
    """A resume's command line for Hydra: its train.*, device and hydra.* keys; Refused in one
    line naming the first other key it sets to another value than the run's own (``saved``).
    Those are composed over the run's own agent and compared with the run's values, then
    dropped: the run goes on with its own config, and under the default agent and env they
    might not compose (agent.tau) or validate (a SAC run's env.control=torque)."""
    kept = resume.honoured(overrides)
    if len(kept) == len(overrides):
        return overrides
    kind = saved.agent.kind
    others = []
    for line, o in zip(overrides, parsed, strict=True):
        if o.key_or_group != "agent" or o.is_delete():
            others.append(line)
        elif str(o.value()) != kind:  # agent=<its own kind> is accepted, another refused
            raise Refused(f"bad config: {resume.not_honoured('agent', str(o.value()), kind)}")
    mine = leaves(composed([f"agent={kind}", *others]))
    base = leaves(composed([f"agent={kind}", *kept]))
    keys = [o.partition("=")[0].lstrip("+~") for o in overrides]
    why = resume.unhonoured(mine, base, saved, keys)
    if why:  # a key a resume would not take from the command line, set there
        raise Refused(f"bad config: {why}")
    return kept


def leaves(cfg: DictConfig) -> dict:
    """A composed config's values by dotted key, resolved, Hydra's own node aside."""
    with open_dict(cfg):
        del cfg["hydra"]
    try:
        return resume.leaves(OmegaConf.to_container(cfg, resolve=True))
    except Exception as err:  # an interpolation that cannot resolve, a value of another type
        raise Refused(f"bad config: {one_line(err)}") from None


def config_of(overrides: list[str]) -> Config:
    """The validated config train.py would run with these overrides (no sweep), or Refused."""
    register()
    try:
        refuse_unknown_keys(OverridesParser.create().parse_overrides(overrides))
    except HydraException as err:
        raise Refused(f"bad overrides: {one_line(err)}") from None
    except checks.ConfigError as err:
        raise Refused(f"bad config: {err}") from None
    return validated(composed(overrides))


def validated(cfg: DictConfig) -> Config:
    with open_dict(cfg):
        del cfg["hydra"]
    try:
        return validate(cfg)
    except ValueError as err:
        raise Refused(f"bad config: {err}") from None


def refuse_unknown_keys(parsed) -> None:
    """A key the schema lacks, however it is spelled (``agent.gama=``, ``+agent.gama=``)."""
    groups = {p.name for p in ROOT.iterdir() if p.is_dir()}
    groups.add("agent")  # its choices are the agent registry's, stored by config.register
    # Without agent=, a preset (+experiment=reach_sac) may choose any agent: a key of none is
    # refused here, and the composed config checks the rest against the agent it has.
    kinds = agents.kinds()
    for o in parsed:  # the agents chosen (several in a sweep): their fields are agent.<key>
        if o.key_or_group == "agent":
            kinds = tuple(
                str(v) for v in (o.sweep_iterator() if o.is_sweep_override() else [o.value()])
            )
    for o in parsed:
        key = o.key_or_group
        if key in groups or "/" in key or key.split(".")[0] == "hydra":
            continue
        if not is_key(key, kinds):
            value = o.input_line.partition("=")[2] if o.is_sweep_override() else o.value()
            checks.require(key, value, False, unknown_key(key, kinds))
    refuse_deletions(
        parsed, lambda key: group_options(key, groups), lambda key: is_node(key, kinds)
    )


def group_options(key: str, groups: set[str]) -> list[str] | None:
    """The options of config group ``key`` (the agents, or its YAML files); None for a key."""
    if key == "agent":
        return list(agents.kinds())
    if key not in groups:
        return None
    return sorted(p.name[:-5] for p in (ROOT / key).iterdir() if p.name.endswith(".yaml"))


def refuse_empty_resume(parsed) -> None:
    """``train.resume=''`` (or each empty value of a sweep of it) names no run: it would start
    a new one, which a resume never means."""
    for o in parsed:
        if o.key_or_group == "train.resume" and not o.is_delete():
            values = list(o.sweep_iterator()) if o.is_sweep_override() else [o.value()]
            for value in (getattr(v, "text", v) for v in values):  # a sweep's quoted strings
                checks.require(
                    "train.resume",
                    value,
                    not isinstance(value, str) or value.strip() != "",
                    "names no run: give its directory or checkpoint.pt, or leave train.resume "
                    "out for a new run",
                )


def resumed_config(cfg: Config, named: frozenset[str]) -> Config:
    """The config of the run ``cfg.train.resume`` names, with the train.* ``named`` here; or
    Refused in one line."""
    try:
        return resume.check(cfg.train.resume, "cpu", cfg.train, named)
    except (FileNotFoundError, CheckpointError) as err:
        raise Refused(str(err)) from None
    except checks.ConfigError as err:  # the run's own train.* with those named here
        raise Refused(f"bad config: {err}") from None


def check_run_dir(run_dir: Path, cfg: Config, named: frozenset[str]) -> Config | None:
    """Refused unless ``run_dir`` can take this run; the resumed run's config, if one is."""
    here = Path.cwd().resolve()
    if str(run_dir) in ("", ".") or run_dir.resolve() == here:
        raise Refused(
            f"hydra.run.dir={str(run_dir)!r} is the current directory: a run needs a directory "
            "of its own (leave hydra.run.dir out for outputs/runs/<time>)"
        )
    if resume.is_held_elsewhere(run_dir):
        raise Refused(f"{run_dir} is in use by another pixelreach process (a run still going)")
    saved = resumed_config(cfg, named) if cfg.train.resume else None
    if run_dir.exists() and not run_dir.is_dir():
        raise Refused(f"hydra.run.dir={run_dir} is a file, not a directory")
    # run.lock alone is a start that was killed before it wrote anything: free, not a run
    left = [p for p in run_dir.iterdir() if p.name != resume.LOCK] if run_dir.is_dir() else []
    if not cfg.train.resume and left:
        raise Refused(
            f"hydra.run.dir={run_dir} is not empty: a new run needs a new or empty directory "
            f"(to continue a run there, train.resume={run_dir})"
        )
    return saved


def claim(run_dir: Path) -> None:
    """The run directory, created and locked for this process; Refused naming the path and the
    cause where the filesystem will not have it, with any folder made here removed again."""
    made = next((p for p in reversed([run_dir, *run_dir.parents]) if not p.exists()), None)
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        resume.hold(run_dir)
    except resume.LockedError as err:
        raise Refused(str(err)) from None
    except OSError as err:
        if made is not None and made.is_dir():
            shutil.rmtree(made, ignore_errors=True)  # only folders this call created
        raise Refused(cannot_use("hydra.run.dir", run_dir, err)) from None


def cannot_use(key: str, path: Path, err: OSError) -> str:
    where = f" ({err.filename})" if err.filename and str(err.filename) != str(path) else ""
    return f"{key}={path}: cannot create the run's files there{where}: {err.strerror or err}"


def quote(path: str) -> str:
    """A path as one Hydra override value, whatever ``=``, ``,`` or quotes it holds."""
    return "'" + path.replace("\\", "\\\\").replace("'", "\\'") + "'"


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
    if not lists:  # -m with one job: its overrides compose as a run's
        check_job_dir(composed(first), first, total)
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
