"""The front door: a short README whose set-up commands come first, links that resolve, and
results tables that are what their committed data renders."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from docsgen import tables
from pixelreach.tools import table_data

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_the_readme_is_short_and_starts_with_the_two_set_up_commands():
    lines = README.splitlines()
    assert len(lines) <= 250
    head = "\n".join(lines[:40])
    assert "make install" in head and "make test" in head


def test_every_relative_link_of_the_readme_resolves():
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README)
    local = [link for link in links if "://" not in link]
    assert local and [link for link in local if not (ROOT / link).exists()] == []


def test_every_table_is_what_its_committed_data_renders():
    assert tables.refresh(check=True) == []


def test_a_number_typed_into_a_table_is_caught(tmp_path, monkeypatch):
    data = json.loads((tables.DATA / "learn.json").read_text())
    page = tmp_path / "page.md"
    table = tables.render_learn(data)
    page.write_text(f"<!-- table:learn -->\n{table}\n<!-- /table:learn -->\n")
    monkeypatch.setattr(tables, "pages", lambda: [page])
    assert tables.refresh(check=True) == []
    first = re.search(r"\| (\d\.\d\d)", table).group(1)  # a figure of the table
    page.write_text(page.read_text().replace(first, "0.01", 1))
    assert tables.refresh(check=True) == [page]


def test_the_headline_table_states_how_many_seeds_got_there():
    table = tables.render_learn(json.loads((tables.DATA / "learn.json").read_text()))
    assert re.search(r"\(\d/5\)", table) and "seeds" in table


# Tables that are not results: settings, messages, names and what others published.
NOT_RESULTS = (
    "| input | message (exit 2) |",  # agents.md: the refusals
    "| original (Table 2, ArmPlugin.cpp) | override | default |",  # configuration.md
    "| extension | base class | registry | chosen by |",  # extending.md
    "| preset | gain |",  # lesson-guide.md: the sim gap's presets (pixelreach/env/simgap.py)
    "| port | control | agent | rewards | reported |",  # original.md: other ports, as published
    "| signal | who sends it | what the run does |",  # checkpoints.md: the stop signals
)


def test_every_results_table_is_rendered_from_data():
    """A table outside a marked block is typed by hand, unless it is one of NOT_RESULTS (or the
    configuration reference, which tests/tools/test_config_reference.py regenerates)."""
    typed = []
    for page in tables.pages():
        if page.name == "config-reference.md":
            continue
        text = re.sub(
            r"<!-- table:([\w-]+) -->\n.*?<!-- /table:\1 -->", "", page.read_text(), flags=re.S
        )
        for block in re.findall(r"(?m)^(\|.*\|)\n\|[-|]+\|\n", text):
            if not block.startswith(NOT_RESULTS):
                typed.append(f"{page.name}: {block[:60]}")
    assert typed == []


def test_every_data_file_is_shown_and_every_marked_table_has_one():
    data = {path.stem for path in tables.DATA.glob("*.json")}
    assert tables.names() == data


def test_a_number_typed_into_a_rows_table_is_caught(tmp_path, monkeypatch):
    name = "sweeps-lr-study"
    page = tmp_path / "page.md"
    table = tables.render(name)
    page.write_text(f"<!-- table:{name} -->\n{table}\n<!-- /table:{name} -->\n")
    monkeypatch.setattr(tables, "pages", lambda: [page])
    assert tables.refresh(check=True) == []
    page.write_text(page.read_text().replace("0.796", "0.801", 1))
    assert tables.refresh(check=True) == [page]
    tables.refresh()  # re-rendered from the data: the typed number is gone
    assert "0.801" not in page.read_text() and "0.796" in page.read_text()


def test_a_rows_table_formats_numbers_and_prints_text_as_it_is():
    data = table_data.rows_table(
        [
            "what",
            {"title": "mean ± std", "format": "{:.2f} ± {:.2f}"},
            {"title": "n", "format": "{:,}"},
        ],
        [["a", [0.5, 0.25], 12345], ["b", "never (0/5)", 7]],
        source="a test",
    )
    assert table_data.render_rows(data).splitlines() == [
        "| what | mean ± std | n |",
        "|---|---|---|",
        "| a | 0.50 ± 0.25 | 12,345 |",
        "| b | never (0/5) | 7 |",
    ]
    assert json.loads(table_data.dumps(data)) == data


def test_a_marked_table_without_data_is_an_error(tmp_path, monkeypatch):
    page = tmp_path / "page.md"
    page.write_text("<!-- table:no-such-table -->\n| a |\n|---|\n<!-- /table:no-such-table -->\n")
    monkeypatch.setattr(tables, "pages", lambda: [page])
    with pytest.raises(FileNotFoundError, match="no-such-table"):
        tables.refresh(check=True)
