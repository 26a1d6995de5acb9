"""Results tables rendered from committed data, never typed: each table of a page sits between
``<!-- table:<name> -->`` and ``<!-- /table:<name> -->`` and is rendered from docs/data/<name>.json
by the command that wrote that file: ``pixelreach-bench learn --docs`` (``learn``),
``pixelreach-bench backward --docs`` (``backward``), ``pixelreach-bench sac --docs``
(``sac-sb3``), ``pixelreach-reproduce --docs`` (``reproduction-*``) and
``pixelreach-study <sweep> --docs NAME``. The other data files hold figures that were typed into
the pages before this module existed, moved here as they were; their ``source`` names the
command that made them.

A data file with ``columns`` and ``rows`` is a *rows table* (:func:`render_rows`), the form every
table without a renderer of its own takes: each column a title and an optional ``format`` (a
``str.format`` template, given a number or, for a cell of several numbers, a list), each row one
cell per column, a string cell printed as it is. Its other keys say where the figures came from
and are not rendered: ``source`` (the command), ``machine``, ``when`` (where it was recorded),
``note``, and ``first_committed`` (the commit, and its date, whose page first held the table's
first row as it reads now).

    python -m pixelreach.tools.tables            # re-render every table of README.md and docs/
    python -m pixelreach.tools.tables --check    # exit 1, naming the page, if one is stale
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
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


def _cell(value, column: dict) -> str:
    if isinstance(value, str):
        return value
    fmt = column.get("format", "{}")
    return fmt.format(*value) if isinstance(value, list) else fmt.format(value)


def render_rows(data: dict) -> str:
    """A rows table: a header of the columns' titles, then one line per row."""
    columns = [{"title": c} if isinstance(c, str) else c for c in data["columns"]]
    lines = ["| " + " | ".join(c["title"] for c in columns) + " |", "|" + "---|" * len(columns)]
    for row in data["rows"]:
        if len(row) != len(columns):
            raise ValueError(f"a row of {len(row)} cells under {len(columns)} columns: {row}")
        lines.append(
            "| " + " | ".join(_cell(v, c) for v, c in zip(row, columns, strict=True)) + " |"
        )
    return "\n".join(lines)


def rows_table(columns: list, rows: list[list], **meta) -> dict:
    """The data of a rows table, for :func:`save`: ``meta`` says where its figures came from."""
    return {**meta, "columns": columns, "rows": rows}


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


def dumps(data: dict) -> str:
    """JSON for a data file: a rows table keeps its keys' order, one column or row a line."""
    if "rows" not in data:
        return json.dumps(data, indent=1, sort_keys=True) + "\n"

    def item(key: str, value) -> str:
        if key not in ("columns", "rows"):
            return f" {json.dumps(key)}: {json.dumps(value, ensure_ascii=False)}"
        inner = ",\n".join("  " + json.dumps(v, ensure_ascii=False) for v in value)
        return f' "{key}": [\n{inner}\n ]'

    return "{\n" + ",\n".join(item(k, v) for k, v in data.items()) + "\n}\n"


def save(name: str, report: dict) -> Path:
    """Commit-ready data for table ``name`` (docs/data/<name>.json), and every page re-rendered."""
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
    parser = argparse.ArgumentParser(prog="python -m pixelreach.tools.tables")
    parser.add_argument("--check", action="store_true", help="fail if a page's table is stale")
    args = parser.parse_args(argv)
    stale = refresh(check=args.check)
    for page in stale:
        verb = "is stale" if args.check else "re-rendered"
        print(f"{page.relative_to(ROOT)} {verb}", file=sys.stderr if args.check else sys.stdout)
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
