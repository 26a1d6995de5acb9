"""The runs pixelreach-reproduce reads back: one per job of a stage's sweep, with its
overrides, its results and its per-episode record, and the measures taken on them."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from pixelreach.training.metrics import rolling_accuracy

# How the committed tables were made: the runs, then their publication into docs/.
SOURCE = (
    "pixelreach-reproduce{flags} --out outputs/reproduce, then "
    "python -m docsgen.reproduction outputs/reproduce (make reproduce)"
)


@dataclass
class Run:
    overrides: dict[str, str]
    results: dict
    wins: np.ndarray  # per episode
    epsilon: np.ndarray  # ε at each episode's end


def read_runs(sweep: Path) -> list[Run]:
    """Every finished job of a sweep (a results.json), in the order of its directory names."""
    runs = []
    for job in sorted(p for p in sweep.iterdir() if (p / "results.json").is_file()):
        overrides = {}
        for item in yaml.safe_load((job / ".hydra" / "overrides.yaml").read_text()) or []:
            key, _, value = item.partition("=")
            overrides[key.lstrip("+")] = value
        with open(job / "episodes.csv") as f:
            rows = list(csv.DictReader(f))
        wins = np.array([r["outcome"] == "win" for r in rows])
        epsilon = np.array([float(r["exploration"]) for r in rows])
        runs.append(Run(overrides, json.loads((job / "results.json").read_text()), wins, epsilon))
    return runs


def at(run: Run, n: int, window: int = 100) -> float | None:
    """The run's accuracy over the ``window`` episodes up to episode n (None: it ran fewer)."""
    return float(rolling_accuracy(list(run.wins), window)[n - 1]) if len(run.wins) >= n else None


def cumulative(run: Run, n: int) -> float | None:
    """The run's accuracy over its first n episodes (None: it ran fewer)."""
    return float(run.wins[:n].mean()) if len(run.wins) >= n else None


def spread(values: list[float | None]) -> dict | None:
    """Median, least and most of the values a seed reached (None: it ran short of the episode)."""
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": float(np.median(values)), "min": min(values), "max": max(values)}
