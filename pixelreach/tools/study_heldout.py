"""pixelreach-study's held-out columns: what the evaluations during training (train.eval_every)
and evaluate.py's runs afterwards found, per group of jobs."""

from __future__ import annotations

import numpy as np

from pixelreach.tools.jobs import Job


def mean(values) -> float | None:
    """The mean of the values that are not None; None when none is."""
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def heldout_columns(
    done: list[Job], budget_minutes: float | None = None, by_episode: int | None = None
) -> dict:
    """The held-out columns of one group's finished jobs: the last rate, the first >= 90 %, the
    best and the last five; with ``budget_minutes`` (``by_episode``), each run's figures within
    that much training time (those training episodes); and evaluate.py's later figures."""
    row: dict = {}
    evals = [j for j in done if j.results.get("eval_history")]
    if evals:
        rates = [j.results["eval_reach_rate"] for j in evals]
        row["mean_eval_reach_rate"] = mean(rates)
        row["std_eval"] = float(np.std(rates))
        # The targets are medians over seeds. A greedy policy swings between evaluations:
        # each run's best one and the mean of its last five say more than its last alone.
        row["median_eval_reach_rate"] = float(np.median(rates))
        row["eval_range"] = f"{min(rates):.2f}-{max(rates):.2f}"
        histories = [[rate for _, rate, _ in j.results["eval_history"]] for j in evals]
        row["median_best_eval"] = float(np.median([max(h) for h in histories]))
        row["median_last5_eval"] = float(np.median([np.mean(h[-5:]) for h in histories]))
        # ...and how far those five swing: their standard deviation, the swing's measure
        row["median_last5_std"] = float(np.median([np.std(h[-5:]) for h in histories]))
        reached = [j.results.get("episodes_to_eval_90") for j in evals]
        reached = [e for e in reached if e is not None]
        row["mean_episodes_to_eval_90"] = mean(reached)
        row["reached_eval_90"] = f"{len(reached)}/{len(evals)}"
        if budget_minutes is not None:
            row.update(within_budget(evals, budget_minutes))
        if by_episode is not None:
            row.update(within_episodes(evals, by_episode))
    return row | played_later(done)


def within_budget(evals: list[Job], minutes: float) -> dict:
    """Each run's held-out evaluations begun within ``minutes`` of training wall time (by_then's
    columns). Runs from before evaluations kept their time are left out (the count says of how
    many)."""
    timed = [j for j in evals if None not in j.results.get("eval_wall_seconds", [None])]
    cut = []
    for j in timed:
        pairs = zip(j.results["eval_wall_seconds"], j.results["eval_history"], strict=True)
        cut.append([rate for wall, (_, rate, _) in pairs if wall <= minutes * 60])
    return by_then(cut, f"{minutes:g}min") if timed else {}


def within_episodes(evals: list[Job], episodes: int) -> dict:
    """Each run's held-out evaluations at training episodes up to ``episodes`` (by_then's
    columns): runs of one seed and training compared where each had trained as long."""
    cut = [[rate for ep, rate, _ in j.results["eval_history"] if ep <= episodes] for j in evals]
    return by_then(cut, f"ep{episodes}")


def by_then(cut: list[list[float]], label: str) -> dict:
    """From each run's evaluations up to a limit: the median and range of the last, the median
    mean and standard deviation of the last five (how far the greedy policy swings), and how
    many runs had one of at least 90 %. A run with none by then counts as 0: nothing was shown
    to work."""
    last = [rates[-1] if rates else 0.0 for rates in cut]
    five = [rates[-5:] or [0.0] for rates in cut]
    reached = sum(any(r >= 0.9 for r in rates) for rates in cut)
    return {
        f"median_eval_at_{label}": float(np.median(last)),
        f"eval_at_{label}_range": f"{min(last):.2f}-{max(last):.2f}",
        f"median_last5_at_{label}": float(np.median([np.mean(f) for f in five])),
        f"median_last5_std_at_{label}": float(np.median([np.std(f) for f in five])),
        f"reached_eval_90_by_{label}": f"{reached}/{len(cut)}",
    }


def played_later(jobs: list[Job]) -> dict:
    """What evaluate.py found afterwards, where it was run on a job (its eval_clean.json:
    seeded placements drawn as in training, none of them the held-out set's): the median reach
    rate over the jobs, the range, and how many jobs and episodes each."""
    found = [j.evaluated for j in jobs if j.evaluated is not None]  # read by jobs.read_job
    if not found:
        return {}
    rates = [f["reach_rate"] for f in found]
    return {
        "median_evaluate_reach_rate": float(np.median(rates)),
        "evaluate_range": f"{min(rates):.2f}-{max(rates):.2f}",
        "evaluate_runs_episodes": f"{len(found)} x "
        + "/".join(sorted({str(f["episodes"]) for f in found})),
    }
