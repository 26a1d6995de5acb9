"""The one-line refusal of a command line, shared by train and evaluate: Hydra's flags read by
Hydra's own parser (so a bad flag is one line, not its usage), the overrides' grammar, the
deletions no run can take, train's composition, and Hydra's messages cut to their first
sentences."""

from __future__ import annotations

import re
import sys
from argparse import Namespace
from collections.abc import Callable, Iterable
from importlib import resources

from hydra import compose, initialize_config_module
from hydra._internal.utils import get_args_parser
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf

from pixelreach.agent import AGENTS
from pixelreach.training import agents
from pixelreach.training.config import Config, called_as, structured, unknown_key

ROOT = resources.files("pixelreach.conf")  # the config groups are its folders


class Refused(Exception):
    """The command cannot run; the message is the one line to print."""


class Done(Exception):
    """The command has nothing to do (a resume of a finished run): one line, exit 0."""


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
