"""The front door: a short README whose set-up commands come first, links that resolve, and
results tables that are what their committed data renders."""

from __future__ import annotations

import json
import re
from pathlib import Path

from pixelreach.tools import tables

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
