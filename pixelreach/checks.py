"""Range checks for the config dataclasses, in one message format: ``<key>=<value> <bound>``.

Every config (the env's, each agent's, training's) validates its own fields with these, given the
key path it sits at (``env.``, ``agent.``), so a bad value is one line that names the key and its
bound wherever it was set: a command-line override, a preset, or a ``gymnasium.make`` keyword.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Sequence

FLOAT32_MAX = 3.4028234663852886e38  # the largest finite float32: torch's default dtype


class ConfigError(ValueError):
    """A value outside its bound; the message names the key, the value and the bound."""


def require(key: str, value, ok: bool, bound: str) -> None:
    if not ok:
        raise ConfigError(f"{key}={value!r} {bound}")


def _number(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def finite(key: str, value) -> None:
    require(key, value, _number(value) and math.isfinite(value), "must be a finite number")


def integer(key: str, value, low: int, high: int | None = None) -> None:
    """A whole number in [low, high] (high None: no upper bound)."""
    ok = isinstance(value, numbers.Integral) and not isinstance(value, bool) and value >= low
    if high is None:
        require(key, value, ok, f"must be a whole number >= {low}")
    else:
        require(key, value, ok and value <= high, f"must be a whole number in [{low}, {high}]")


def within_episode(key: str, value: int, max_steps: int) -> None:
    """A count of agent steps one episode must hold (a return, a stack, a sequence)."""
    require(
        key,
        value,
        value <= max_steps,
        f"must be <= env.max_steps={max_steps} (it spans agent steps of one episode)",
    )


def positive(key: str, value, high: float | None = None) -> None:
    """A finite number > 0 (and <= high when given)."""
    finite(key, value)
    if high is None:
        require(key, value, value > 0, "must be > 0")
    else:
        require(key, value, 0 < value <= high, f"must be in (0, {high}]")


def positive32(key: str, value) -> None:
    """A finite number > 0 that a float32 holds: torch takes it as one (an lr, a clip)."""
    positive(key, value)
    require(key, value, value <= FLOAT32_MAX, "must be <= 3.4e38, the largest float32")


def within(key: str, value, low: float, high: float) -> None:
    """A finite number in [low, high]."""
    finite(key, value)
    require(key, value, low <= value <= high, f"must be in [{low}, {high}]")


def choice(key: str, value, choices: Iterable) -> None:
    choices = tuple(choices)
    require(key, value, value in choices, f"must be one of {', '.join(map(str, choices))}")


def interval(key: str, value, low: float, high: float) -> None:
    """A [lo, hi] pair of finite numbers with low <= lo <= hi <= high."""
    ok = isinstance(value, (list, tuple)) and len(value) == 2 and all(map(_number, value))
    ok = ok and all(map(math.isfinite, value)) and low <= value[0] <= value[1] <= high
    require(
        key, list(value) if ok else value, ok, f"must be [lo, hi] with {low} <= lo <= hi <= {high}"
    )


def vector(key: str, value, size: int, bound: float) -> None:
    """``size`` finite numbers, each within ±bound."""
    ok = isinstance(value, (list, tuple)) and len(value) == size and all(map(_number, value))
    ok = ok and all(math.isfinite(v) and abs(v) <= bound for v in value)
    require(key, value, ok, f"must be {size} finite numbers within ±{bound}")


def widths(key: str, value) -> None:
    """A network's hidden layer widths: a non-empty list of whole numbers >= 1."""
    ok = isinstance(value, Sequence) and not isinstance(value, str) and len(value) > 0
    ok = ok and all(isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in value)
    require(key, value, ok, "must be a non-empty list of whole numbers >= 1")
