"""This repository's results tables, rendered from committed data, never typed: each table of a
page sits between ``<!-- table:<name> -->`` and ``<!-- /table:<name> -->`` and is rendered from
docs/data/<name>.json. The user tools write such a file where ``--table`` says
(``pixelreach-bench learn --table docs/data/learn.json``, ``pixelreach-bench backward``,
``sac`` and ``sac-pixels``, ``pixelreach-study <sweep> --table docs/data/NAME.json``);
``python -m docsgen.reproduction`` publishes pixelreach-reproduce's. The other data files hold
figures that were typed into the pages before the tables were rendered, moved here as they were;
their ``source`` names the command that made them.

A data file with ``columns`` and ``rows`` is a rows table (pixelreach/tools/table_data.py), the
form every table without a renderer of its own takes. Besides what that module describes, a data
file may say ``first_committed`` (the commit, and its date, whose page first held the table's
first row as it reads now).

    python -m docsgen.tables            # re-render every table of README.md and docs/ (make tables)
    python -m docsgen.tables --check    # exit 1, naming the page, if one is stale
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

from pixelreach.tools.table_data import dumps, render_rows

# docsgen lives in the repository, beside docs/, and is never installed: its own place finds it.
ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"


def _range(stat: dict | None, fmt: str = "{:.2f}") -> str:
    if stat is None:
        return "—"
    low, mid, high = (fmt.format(stat[k]) for k in ("min", "median", "max"))
    return mid if low == high else f"{mid} ({low}–{high})"


def _reached(row: dict, key: str) -> str:
    """An "episodes to" figure with how many of the seeds got there at all."""
    stat = row[key]
    got = 0 if stat is None else stat["n"]
    return f"{_range(stat, '{:.0f}')} ({got}/{row['runs']})"


def render_learn(report: dict) -> str:
    """The headline table: both objectives, median (range) over seeds, each "episodes to" with
    the count of seeds that got there, and each bar with the seeds that met it."""
    seeds = report["runs"] and len({r["seed"] for r in report["runs"]})
    lines = [
        "| objective | last-100 accuracy at episode 100 | at episode 200 | "
        "episodes to 90 % (seeds that got there) | episodes to 95 % | bars met |",
        "|---|---|---|---|---|---|",
    ]
    for objective, row in report["summary"].items():
        bars = "; ".join(
            f"{key.split(': ', 1)[1]}: {value}"
            for key, value in row.items()
            if key.startswith(("floor:", "aim:"))
        )
        lines.append(
            f"| {objective} | {_range(row['accuracy_at_100'])} | {_range(row['accuracy_at_200'])}"
            f" | {_reached(row, 'episodes_to_90')} | {_reached(row, 'episodes_to_95')} | {bars} |"
        )
    machine = report.get("machine", {})
    lines += [
        "",
        f"Median (range) over {seeds} seeds, {report['when'][:10]}, on "
        f"{machine.get('cpu') or machine.get('processor')} ({machine.get('cpu_count')} cores), "
        f"{report['jobs_in_parallel']} runs at a time.",
    ]
    return "\n".join(lines)


def render_backward(report: dict) -> str:
    """SAC's and TD3's update with the hand-written gradients and with autograd."""
    lines = [
        "| agent, sizes | manual ms / update | autograd ms / update | autograd / manual |",
        "|---|---|---|---|",
    ]
    ms = report["ms_per_update"]
    for stem, ratio in report["manual_speedup"].items():
        lines.append(
            f"| {stem} | {ms[stem + ' manual']:.3f} | {ms[stem + ' autograd']:.3f} | {ratio:.2f} |"
        )
    c, machine = report["config"], report["machine"]
    sizes = "; ".join(
        f"{name}: {s['hidden_sizes']} units, batch {s['batch_size']}"
        for name, s in c["sizes"].items()
    )
    lines += [
        "",
        f"Median over {c['repeats']} interleaved repeats of {c['updates_per_block']} updates, "
        f"{c['torch_threads']} torch thread ({sizes}), {report['when'][:10]}, on "
        f"{machine.get('cpu') or machine.get('processor')}.",
    ]
    return "\n".join(lines)


# Tables with a renderer of their own; every other name is a rows table.
RENDERERS: dict[str, Callable[[dict], str]] = {"learn": render_learn, "backward": render_backward}
MARKER = re.compile(r"<!-- table:([\w-]+) -->")


def render(name: str) -> str:
    path = DATA / f"{name}.json"
    if not path.is_file():
        raise FileNotFoundError(f"table {name!r} has no data file {path.relative_to(ROOT)}")
    return RENDERERS.get(name, render_rows)(json.loads(path.read_text()))


def pages() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _block(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- table:{name} -->\n)(.*?)(<!-- /table:{name} -->)", re.S)


def rendered(text: str) -> str:
    """``text`` with every table block re-rendered from its data file."""
    for name in dict.fromkeys(MARKER.findall(text)):
        if not _block(name).search(text):
            raise ValueError(f"<!-- table:{name} --> has no closing <!-- /table:{name} -->")
        table = render(name)
        text = _block(name).sub(lambda m, t=table: m.group(1) + t + "\n" + m.group(3), text)
    return text


def names() -> set[str]:
    """The tables that README.md and docs/ mark."""
    return {name for page in pages() for name in MARKER.findall(page.read_text())}


def refresh(check: bool = False) -> list[Path]:
    """Re-render every page's tables; with ``check``, write nothing and return the stale."""
    stale = []
    for page in pages():
        text = page.read_text()
        new = rendered(text)
        if new != text:
            stale.append(page)
            if not check:
                page.write_text(new)
    return stale


def save(name: str, report: dict) -> Path:
    """Commit-ready data for table ``name`` (docs/data/<name>.json), and every page re-rendered
    (for this repository's own generators: tube_pixels, reproduction)."""
    return save_all({name: report})[0]


def save_all(reports: dict[str, dict]) -> list[Path]:
    """:func:`save` for several tables at once, the pages re-rendered when all are written."""
    DATA.mkdir(parents=True, exist_ok=True)
    paths = [DATA / f"{name}.json" for name in reports]
    for path, report in zip(paths, reports.values(), strict=True):
        path.write_text(dumps(report))
    refresh()
    return paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m docsgen.tables")
    parser.add_argument("--check", action="store_true", help="fail if a page's table is stale")
    args = parser.parse_args(argv)
    stale = refresh(check=args.check)
    for page in stale:
        verb = "is stale" if args.check else "re-rendered"
        print(f"{page.relative_to(ROOT)} {verb}", file=sys.stderr if args.check else sys.stdout)
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
