"""The one-line refusal of a command line, shared by train and evaluate: Hydra's flags read by
Hydra's own parser (so a bad flag is one line, not its usage), the overrides' grammar, the
deletions no run can take, and Hydra's messages cut to their first sentences."""

from __future__ import annotations

import sys
from argparse import Namespace
from collections.abc import Callable, Iterable

from hydra._internal.utils import get_args_parser
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException

from pixelreach.training.config import called_as


class Refused(Exception):
    """The command cannot run; the message is the one line to print."""


class Done(Exception):
    """The command has nothing to do (a resume of a finished run): one line, exit 0."""


def refuse(err: Refused) -> None:
    print(f"error: {err}", file=sys.stderr)
    sys.exit(2)


def hydra_args(argv: list[str]) -> Namespace:
    """``argv`` as Hydra will read it (its flags, and ``.overrides``), or Refused in one line
    where Hydra's parser would print its usage and the error."""
    parser = get_args_parser()

    def error(message: str) -> None:
        raise Refused(f"{message} ({called_as()} --help explains the command)")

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
                fix = f"key=value, e.g. {key}=<value> ({called_as()} --cfg job shows them)"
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
