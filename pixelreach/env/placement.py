"""Where a task's target goes each episode: ranges drawn from the env's ``np_random``, evenly
spaced evaluation placements that span them, and the curriculum level that shrinks them.

A placement is a reset ``options`` dict ({"target_x": 1.1}, {"goal_radius": 1.2, ...}); a task
draws the keys its options leave out, so ``reset(options=placement)`` repeats one exactly.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np


def is_number(value) -> bool:
    """A finite real number (a placement's coordinate); a bool or a string is none."""
    real = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    return real and math.isfinite(value)


@dataclass(frozen=True)
class Span:
    """One drawn coordinate: the option ``key`` it sets and its [low, high] range."""

    key: str
    low: float
    high: float
    radial: bool = False  # a radius: drawn uniform in area, so an annulus is covered evenly

    def scaled(self, level: float) -> tuple[float, float]:
        """The range shrunk to ``level`` (0..1) of its width about its centre."""
        if level == 1.0:  # the configured numbers themselves, not centre ± half
            return self.low, self.high
        centre, half = (self.low + self.high) / 2, (self.high - self.low) / 2 * level
        return centre - half, centre + half

    def draw(self, rng: np.random.Generator, level: float) -> float:
        low, high = self.scaled(level)
        if self.radial:
            return float(np.sqrt(rng.uniform(low * low, high * high)))
        return float(rng.uniform(low, high))


def draw(spans, rng: np.random.Generator, options: dict, level: float) -> dict[str, float]:
    """Each span's value: the option's when given (and not None), else a draw, in span order."""
    out = {}
    for span in spans:
        given = options.get(span.key)
        out[span.key] = span.draw(rng, level) if given is None else float(given)
    return out


def grid(spans, n: int, level: float = 1.0) -> list[dict[str, float]]:
    """``n`` placements spanning the ranges (shrunk to ``level``), edges included: evenly spaced
    for one span; for a radius and an angle, rings x angles (about sqrt(n) rings, evenly spaced
    radii, each ring's angles evenly spaced from end to end)."""
    if len(spans) == 1:
        return [{spans[0].key: float(v)} for v in np.linspace(*spans[0].scaled(level), n)]
    radius, angle = spans
    rings = max(1, min(n, round(np.sqrt(n))))
    per_ring = [n // rings + (i < n % rings) for i in range(rings)]
    radii = _spaced(*radius.scaled(level), rings)
    out = []
    for r, k in zip(radii, per_ring, strict=True):
        out += [{radius.key: r, angle.key: a} for a in _spaced(*angle.scaled(level), k)]
    return out


def _spaced(low: float, high: float, k: int) -> list[float]:
    """k evenly spaced values from low to high; one value is the centre."""
    if k == 1:
        return [(low + high) / 2]
    return [float(v) for v in np.linspace(low, high, k)]


def bounce(x: float, direction: int, travel: float, low: float, high: float) -> tuple[float, int]:
    """Move ``travel`` metres from ``x`` along ``direction`` (+1/-1), turning at low and high.

    The back-and-forth is a walk around a loop of length 2 (high - low): unfolded there, any
    travel (several turns in one step included) is one addition and a modulo."""
    width = high - low
    if width <= 0.0:
        return low, direction
    s = (x - low) if direction > 0 else 2 * width - (x - low)
    s = (s + travel) % (2 * width)
    return (low + s, 1) if s < width else (low + 2 * width - s, -1)
