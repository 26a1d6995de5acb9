"""The searches' results: each search's trials, its best configuration re-run on fresh seeds,
and the defaults beside them.

    python train.py -m +experiment=tune hydra/sweeper/sampler=<s> hydra.sweep.dir=runs/search_<s>
        [hydra.sweeper.n_trials=N train.max_minutes=M]
    pixelreach-bench learn --objectives gripper --out runs/fresh_<s>.json -- <its best overrides>
    python -m docsgen.searches runs/search_pso runs/search_cmaes runs/search_tpe \\
        --fresh runs/fresh_pso.json runs/fresh_cmaes.json runs/fresh_tpe.json --docs

A search's directory holds one trial a subdirectory (``hydra.job.num``), each with its
overrides and, once it finished, the mean last-100 accuracy of its seeds (results.json).
``pixelreach-bench learn`` re-runs a configuration on seeds 0-4 (its default), which no search
trains. ``--docs`` writes docs/data/searches.json (one row per search, and the defaults from
docs/data/learn.json, the same seeds and episodes) and docs/data/searches-best.json (the best
configurations' values), docs/data/searches-trials.json (every trial's score) and
docs/data/searches-cost.json (what a seed costs with the LSTM off and on);
``--figure`` draws, from that last file, the best score so far against the trial number.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

from docsgen.tables import _range
from pixelreach.tools.bench_env import cpu_name
from pixelreach.tools.table_data import dumps, rows_table

DATA = Path(__file__).resolve().parents[1] / "docs" / "data"
NAMES = {"pso": "PSO (nevergrad)", "cmaes": "CMA-ES (Optuna)", "tpe": "TPE (Optuna)"}
# The report's discussion: "in the worst case (time out) a 100 runs could take up to 15 minutes"
REPORT_MINUTES_PER_100 = 15


def hydra_of(search: Path) -> dict:
    """The search's Hydra config, as its first trial recorded it."""
    return yaml.safe_load((search / "0" / ".hydra" / "hydra.yaml").read_text())["hydra"]


def searched_keys(search: Path) -> set[str]:
    return set(hydra_of(search)["sweeper"]["params"])


def trials(search: Path) -> list[dict]:
    """Every trial of a search in trial order: the values it tried (the searched keys' alone,
    not the command's other overrides), its score (None: it did not finish), how many of its
    seeds train.max_minutes cut short, and when it started and ended (file times, seconds)."""
    keys, out = searched_keys(search), []
    numbered = (p for p in search.iterdir() if p.name.isdigit())
    for trial in sorted(numbered, key=lambda p: int(p.name)):
        overrides = yaml.safe_load((trial / ".hydra" / "overrides.yaml").read_text())
        results = trial / "results.json"
        score = json.loads(results.read_text())["accuracy_last100"] if results.is_file() else None
        seeds = [json.loads(r.read_text()) for r in sorted(trial.glob("seed_*/results.json"))]
        out.append(
            {
                "number": int(trial.name),
                "cut": sum(r["stopped_by"] == "max_minutes" for r in seeds),
                "seeds": [
                    {k: r.get(k) for k in ("steps_per_second", "wall_seconds", "episodes")}
                    for r in seeds
                ],
                "overrides": [o for o in overrides if o.split("=", 1)[0] in keys],
                "score": score,
                "started": (trial / ".hydra" / "overrides.yaml").stat().st_mtime,
                "ended": results.stat().st_mtime if results.is_file() else None,
            }
        )
    return out


def command_of(search: Path) -> str:
    """The command that ran the search, from its first trial's record of it: the sweep
    directory renamed runs/search_<sampler>, the trial's own values left out."""
    hydra, keys = hydra_of(search), searched_keys(search)
    task = [o for o in hydra["overrides"]["task"] if o.split("=", 1)[0] not in keys]
    flags = [
        o
        for o in hydra["overrides"]["hydra"]
        if not o.startswith(("hydra.sweep.dir=", "hydra.mode="))
    ]
    where = f"hydra.sweep.dir=runs/search_{sampler_of(search)}"
    return " ".join(["python train.py -m", *task, *flags, where])


def sampler_of(search: Path) -> str:
    target = hydra_of(search)["sweeper"]["sampler"]["_target_"].rsplit(".", 1)[-1]
    return {"PSOSampler": "pso", "CmaEsSampler": "cmaes", "TPESampler": "tpe"}[target]


def best(done: list[dict]) -> dict:
    return max(done, key=lambda t: (t["score"], -t["number"]))  # the first of equal scores


def fresh_cells(report: dict | None) -> list[str]:
    """Last-100 accuracy at episodes 100 and 200 and the episodes to 95 %, median (range) over
    the report's seeds, with the seeds that reached 95 % at all ("not re-run": no report)."""
    if report is None:
        return ["not re-run", "—", "—", "—"]
    row = report["summary"]["gripper"]
    reached = 0 if row["episodes_to_95"] is None else row["episodes_to_95"]["n"]
    seeds = ", ".join(str(r["seed"]) for r in report["runs"] if r["objective"] == "gripper")
    return [
        seeds,
        _range(row["accuracy_at_100"]),
        _range(row["accuracy_at_200"]),
        f"{_range(row['episodes_to_95'], '{:.0f}')} ({reached}/{row['runs']})",
    ]


def search_row(search: Path, fresh: dict | None) -> tuple[list, dict]:
    name = sampler_of(search)
    all_trials = trials(search)
    done = [t for t in all_trials if t["score"] is not None]
    top = best(done)
    start, end = min(t["started"] for t in all_trials), max(t["ended"] for t in done)
    episodes = sum(seed["episodes"] for t in all_trials for seed in t["seeds"])
    minutes = (end - start) / 60
    report_minutes = episodes / 100 * REPORT_MINUTES_PER_100
    cells = [
        f"{NAMES[name]}, trial {top['number']}",
        f"{len(done)}/{len(all_trials)}",
        f"{minutes:.0f}",
        f"{report_minutes / minutes:.0f}×",
        f"{top['score']:.3f}",
        *fresh_cells(fresh),
    ]
    return cells, {"search": name, "best": top, "trials": all_trials}


COLUMNS = [
    "configuration",
    "trials finished",
    "search wall (minutes)",
    "the report's worst case for as many episodes, over this wall",
    "best trial's score (seeds 1000–1002)",
    "fresh seeds",
    "last-100 at episode 100",
    "at episode 200",
    "episodes to 95 % (seeds that got there)",
]


def best_table(found: list[dict]) -> dict:
    """The best configuration of each search, one row a key, beside the key's default."""
    from omegaconf import OmegaConf

    from pixelreach.cli.checks import config_of

    defaults = OmegaConf.structured(config_of(["objective=gripper"]))
    values = [dict(o.split("=", 1) for o in f["best"]["overrides"]) for f in found]
    keys = sorted({k for v in values for k in v})

    def fmt(text: str) -> str:
        try:
            number = float(text)
        except ValueError:
            return text
        return f"{number:.3g}" if "." in text else text

    def default(key: str) -> str:
        value = OmegaConf.select(defaults, key)
        return "the objective's Table 1 value" if value is None else fmt(str(value))

    rows = [[f"`{k}`", *(fmt(v.get(k, "—")) for v in values), default(k)] for k in keys]
    return rows_table(["key", *(NAMES[f["search"]] for f in found), "default"], rows)


def trials_table(found: list[dict]) -> dict:
    """Every trial's score, one row a trial number, one column a search ("—": not finished; a
    score whose seeds train.max_minutes cut short says how many)."""

    def cell(t: dict | None):
        if t is None or t["score"] is None:
            return "—"
        return t["score"] if not t["cut"] else f"{t['score']:.3f} ({t['cut']} cut)"

    by_number = [{t["number"]: t for t in f["trials"]} for f in found]
    count = max(len(b) for b in by_number)
    rows = [[n, *(cell(b.get(n)) for b in by_number)] for n in range(count)]
    columns = [{"title": NAMES[f["search"]], "format": "{:.3f}"} for f in found]
    return rows_table(["trial", *columns], rows)


def cost_table(found: list[dict]) -> dict:
    """What a seed of a trial costs with the LSTM off and on, over every search's seeds."""
    import statistics

    def span(values: list[float], fmt: str) -> str:
        stat = {"min": min(values), "median": statistics.median(values), "max": max(values)}
        return _range(stat, fmt)

    rows = []
    for lstm in ("False", "True"):
        seeds = [
            seed
            for f in found
            for t in f["trials"]
            if f"agent.use_lstm={lstm}" in t["overrides"]
            for seed in t["seeds"]
        ]
        if seeds:
            rows.append(
                [
                    "on" if lstm == "True" else "off",
                    len(seeds),
                    span([s["steps_per_second"] for s in seeds], "{:.0f}"),
                    span([s["wall_seconds"] / 60 for s in seeds], "{:.1f}"),
                    span([s["episodes"] for s in seeds], "{:.0f}"),
                ]
            )
    columns = ["LSTM", "seeds trained", "agent steps/s", "minutes a seed", "episodes a seed"]
    return rows_table(columns, rows)


def figure(table: dict, path: Path) -> None:
    """The best score so far against the trial number, from the trials' data file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for k, column in enumerate(table["columns"][1:], start=1):
        so_far, xs, ys = None, [], []
        scored = [row for row in table["rows"] if row[k] != "—"]
        for row in table["rows"][: table["rows"].index(scored[-1]) + 1]:  # to its last score
            if row[k] != "—":
                score = float(str(row[k]).split()[0])
                so_far = score if so_far is None else max(so_far, score)
            if so_far is not None:
                xs.append(row[0])
                ys.append(so_far)
        # equal bests overlap: each search a line style of its own, the later ones thinner
        style = ("-", "--", ":", "-.")[(k - 1) % 4]
        width = 3.0 - 0.7 * ((k - 1) % 4)
        ax.step(xs, ys, where="post", linestyle=style, linewidth=width, label=column["title"])
    ax.set_xlabel("trial")
    ax.set_ylabel("best mean last-100 accuracy so far")
    ax.set_title("objective=gripper, 200 episodes, seeds 1000–1002", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("searches", nargs="+", type=Path, help="the searches' sweep directories")
    parser.add_argument(
        "--fresh", nargs="+", required=True, help="bench learn's JSON, one a search (- : none)"
    )
    parser.add_argument("--defaults", type=Path, default=DATA / "learn.json")
    parser.add_argument("--docs", action="store_true")
    parser.add_argument("--figure", type=Path, help="the best-so-far figure's PNG")
    parser.add_argument("--machine", default=f"{cpu_name()}, 2 cores")
    parser.add_argument("--note", default="", help="how the searches were run, for the table")
    args = parser.parse_args()
    if len(args.fresh) != len(args.searches):
        parser.error(f"--fresh: {len(args.fresh)} files for {len(args.searches)} searches")
    rows, found = [], []
    for search, fresh in zip(args.searches, args.fresh, strict=True):
        report = None if fresh == "-" else json.loads(Path(fresh).read_text())
        cells, info = search_row(search, report)
        rows.append(cells)
        found.append(info)
    defaults = json.loads(args.defaults.read_text())
    rows.append(["the defaults (the report's values)", "—", "—", "—", "—", *fresh_cells(defaults)])
    for r in rows:
        print(" | ".join(map(str, r)))
    if args.docs:
        names = " ".join(f"runs/search_{f['search']}" for f in found)
        commands = "; ".join(command_of(search) for search in args.searches)
        fresh = " ".join(
            "-" if f == "-" else f"runs/fresh_{s['search']}.json"
            for f, s in zip(args.fresh, found, strict=True)
        )
        meta = {
            "source": f"{commands}; then for each search pixelreach-bench learn --objectives "
            "gripper --out runs/fresh_<sampler>.json -- <its best trial's values>; then "
            f"python -m docsgen.searches {names} --fresh {fresh} --docs",
            "machine": args.machine,
            "note": args.note,
        }
        (DATA / "searches.json").write_text(dumps(rows_table(COLUMNS, rows, **meta)))
        (DATA / "searches-best.json").write_text(dumps({**meta, **best_table(found)}))
        (DATA / "searches-trials.json").write_text(dumps({**meta, **trials_table(found)}))
        (DATA / "searches-cost.json").write_text(dumps({**meta, **cost_table(found)}))
        print(f"wrote {DATA}/searches{{,-best,-trials,-cost}}.json", file=sys.stderr)
    if args.figure:
        figure(json.loads((DATA / "searches-trials.json").read_text()), args.figure)
        print(f"wrote {args.figure}", file=sys.stderr)


if __name__ == "__main__":
    main()
