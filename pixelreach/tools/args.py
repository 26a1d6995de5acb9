"""The tools' arguments, checked as train checks its keys: every number bounded by its type here
(argparse ``type=``), so a bad one is refused while the command line is parsed, before any job
starts or any file is written, in one line that names the argument and its bound.

Every tool's parser is a :class:`Parser` (its subcommands' too: argparse makes them of the same
class), and every number a :class:`Whole` or :class:`Positive`; tests/tools/test_tool_faults.py
holds each tool's parser to both.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass

from pixelreach.training.config import SEED_MAX


class Parser(argparse.ArgumentParser):
    """argparse, but a refusal is one line on stderr and exit 2, as train's and evaluate's are
    (argparse's own prints the usage block first)."""

    def error(self, message: str):
        print(f"error: {message} ({self.prog} --help)", file=sys.stderr)
        sys.exit(2)

    def _get_value(self, action, arg_string):
        # a bound's refusal as train's are worded, ``--seeds=-3 must be >= 0 ...``, not argparse's
        # ``argument --seeds: ...``
        try:
            return super()._get_value(action, arg_string)
        except argparse.ArgumentError as err:
            if not isinstance(action.type, (Whole, Positive)):
                raise
            flag = action.option_strings[-1] if action.option_strings else action.dest
            raise argparse.ArgumentError(None, f"{flag}={arg_string} {err.message}") from None


@dataclass(frozen=True)
class Whole:
    """A whole number in [low, high]."""

    low: int
    high: int

    def __call__(self, text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = None
        if value is None or not self.low <= value <= self.high:
            raise argparse.ArgumentTypeError(
                f"must be >= {self.low} and <= {self.high}, a whole number"
            )
        return value


@dataclass(frozen=True)
class Positive:
    """A finite number in (0, high]."""

    high: float

    def __call__(self, text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not 0 < value <= self.high:  # NaN fails too
            raise argparse.ArgumentTypeError(f"must be > 0 and <= {self.high:g}")
        return value


def count(high: int, low: int = 1) -> Whole:
    return Whole(low, high)


SEED = Whole(0, SEED_MAX)  # train's seed bound: numpy's legacy seeding takes 32-bit seeds
EPISODES = count(10_000_000)  # train.episodes' bound
STEPS = count(100_000_000)
REPEATS = count(1000)  # train.repeats' bound
UPDATES = count(1_000_000)
JOBS = count(256)
