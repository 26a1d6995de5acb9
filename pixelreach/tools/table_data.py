"""The data of a results table, as the user tools write it with ``--table PATH.json``.

A *rows table* is a dict with ``columns`` and ``rows``: each column a title and an optional
``format`` (a ``str.format`` template, given a number or, for a cell of several numbers, a
list), each row one cell per column, a string cell printed as it is. Its other keys say where
the figures came from and are not rendered: ``source`` (the command), ``machine``, ``when``,
``note``. Other tables (``pixelreach-bench learn`` and ``backward``) are the tool's whole report.

The tools only write the file where they are told; this repository's pages are re-rendered from
its docs/data by ``python -m docsgen.tables``, which is not installed with the package.
"""

from __future__ import annotations

import json
from pathlib import Path

from pixelreach.training.files import write_text


def rows_table(columns: list, rows: list[list], **meta) -> dict:
    """The data of a rows table: ``meta`` says where its figures came from."""
    return {**meta, "columns": columns, "rows": rows}


def _cell(value, column: dict) -> str:
    if isinstance(value, str):
        return value
    fmt = column.get("format", "{}")
    return fmt.format(*value) if isinstance(value, list) else fmt.format(value)


def render_rows(data: dict) -> str:
    """A rows table as Markdown: a header of the columns' titles, then one line per row."""
    columns = [{"title": c} if isinstance(c, str) else c for c in data["columns"]]
    lines = ["| " + " | ".join(c["title"] for c in columns) + " |", "|" + "---|" * len(columns)]
    for row in data["rows"]:
        if len(row) != len(columns):
            raise ValueError(f"a row of {len(row)} cells under {len(columns)} columns: {row}")
        lines.append(
            "| " + " | ".join(_cell(v, c) for v, c in zip(row, columns, strict=True)) + " |"
        )
    return "\n".join(lines)


def dumps(data: dict) -> str:
    """JSON for a data file: a rows table keeps its keys' order, one column or row a line (so a
    re-measured table's diff shows which rows moved)."""
    if "rows" not in data:
        return json.dumps(data, indent=1, sort_keys=True) + "\n"

    def item(key: str, value) -> str:
        if key not in ("columns", "rows"):
            return f" {json.dumps(key)}: {json.dumps(value, ensure_ascii=False)}"
        inner = ",\n".join("  " + json.dumps(v, ensure_ascii=False) for v in value)
        return f' "{key}": [\n{inner}\n ]'

    return "{\n" + ",\n".join(item(k, v) for k, v in data.items()) + "\n}\n"


def add_flag(parser, what: str) -> None:
    """``--table PATH`` on a command (an argparse parser), the same on every one that feeds a
    results table."""
    parser.add_argument(
        "--table", metavar="PATH", help=f"also write {what} as a table's data (JSON) to PATH"
    )


def write(data: dict, path: str | Path) -> Path:
    """Write a table's data to ``path`` (atomically, its folder made); nothing else is touched."""
    return write_text(dumps(data), path)
