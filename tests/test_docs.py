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
    "| robot | DoF (`env.dof`) |",  # robots.md: the registry's robots
    "| key | udacity, udacity4 | iiwa |",  # robots.md: each robot's default places
    "| preset | agent, observation | task | target",  # robots.md: the presets' targets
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


# --- The site's shape: short pages, one title each, links to sections that are there. ---

PAGE_LINES = 300


def doc_pages() -> list[Path]:
    return sorted((ROOT / "docs").glob("*.md"))


def title(text: str) -> str | None:
    return (found := re.search(r"(?m)^# (.+)$", text)) and found.group(1).strip()


def slug(heading: str) -> str:
    """The anchor Python-Markdown's toc gives a heading (its slugify, on the text unmarked)."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link keeps its text
    text = re.sub(r"[`*]", "", text)
    text = text.encode("ascii", "ignore").decode()
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def anchors(text: str) -> set[str]:
    text = re.sub(r"(?ms)^```.*?^```", "", text)  # a '#' in a code block is no heading
    return {slug(h) for h in re.findall(r"(?m)^#{1,6} (.+?)\s*#*$", text)}


def broken_section_links(pages: list[Path]) -> list[str]:
    """Every relative link to `page.md#anchor` or `#anchor` whose heading is not on that page."""
    broken = []
    for page in pages:
        text = page.read_text()
        prose = re.sub(r"(?ms)^```.*?^```", "", text)
        for target, anchor in re.findall(r"\]\(([^)#\s:]*)#([^)\s]+)\)", prose):
            if anchor.startswith("pixelreach."):
                continue  # an object mkdocstrings renders: mkdocs build --strict checks those
            linked = (page.parent / target).resolve() if target else page
            if not linked.exists() or anchor not in anchors(linked.read_text()):
                broken.append(f"{page.name}: {target}#{anchor}")
    return broken


def test_no_page_is_over_the_limit():
    assert [p.name for p in doc_pages() if len(p.read_text().splitlines()) > PAGE_LINES] == []


def test_every_page_has_one_title_of_its_own():
    titles = [title(p.read_text()) for p in doc_pages()]
    assert None not in titles and sorted({t for t in titles if titles.count(t) > 1}) == []


def test_every_link_to_a_section_finds_its_heading():
    assert broken_section_links([*doc_pages(), ROOT / "README.md"]) == []


def test_a_link_to_a_missing_section_and_a_repeated_title_are_caught(tmp_path):
    (tmp_path / "a.md").write_text(
        "# A\n\n## The `reach_sac` preset (5 seeds)\n\nSee [b](b.md#gone).\n"
    )
    (tmp_path / "b.md").write_text("# A\n\n[a](a.md#the-reach_sac-preset-5-seeds), [here](#gone)\n")
    pages = sorted(tmp_path.glob("*.md"))
    assert broken_section_links(pages) == ["a.md: b.md#gone", "b.md: #gone"]
    assert [title(p.read_text()) for p in pages] == ["A", "A"]


# --- Verdicts against their tables: a difference claimed where the seeds' ranges overlap, none
# claimed where ranges can only leave it unsettled, or a minute bound that a run exceeds. ---

DIFFERENCE = re.compile(r"\b(helps|helped|buys)\b", re.I)
NONE = re.compile(
    r"\b(makes?|made) no difference|\bchange[sd]? nothing|\b(buys|helps) nothing|\bno difference",
    re.I,
)
HEDGED = re.compile(r"overlap|not settled|do not (establish|settle)|cannot be told", re.I)
BOUND = re.compile(r"(\d+)-minute (bound|target|limit)", re.I)
RANGE = re.compile(r"^(?:-?[\d.]+ \()?(-?[\d.]+) ?[–-] ?(-?[\d.]+)\)?$")
BLOCK = re.compile(
    r"<!-- table:([\w-]+) -->\n(.*?)<!-- /table:\1 -->\n(.*?)(?=^#|<!-- table:|\Z)", re.S | re.M
)


def table_rows(block: str) -> tuple[list[str], list[list[str]]]:
    lines = [line for line in block.splitlines() if line.startswith("|")]
    cells = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    return (cells[0], cells[2:]) if len(cells) > 2 else ([], [])


def span(cell: str) -> tuple[float, float] | None:
    found = RANGE.match(cell.replace("*", ""))
    return found and (float(found.group(1)), float(found.group(2)))


def top(cell: str) -> float:
    """A cell's largest figure: a range's top, a plain number itself, else 0."""
    found = span(cell)
    return found[1] if found else float(cell) if re.fullmatch(r"[\d.]+", cell) else 0.0


def label(row: list[str]) -> str:
    return re.sub(r"\(.*?\)|`", "", row[0]).strip().lower()


def compared_rows(sentence: str, rows: list[list[str]]) -> list[list[str]]:
    """The rows a sentence names by their first cell; a two-row table's two rows otherwise."""
    named = [r for r in rows if len(label(r)) >= 3 and label(r) in sentence.lower()]
    ranged = [r for r in rows if any(span(c) for c in r[1:])]
    return named if len(named) >= 2 else ranged if len(ranged) == 2 else []


def overlaps(a: list[str], b: list[str]) -> list[bool]:
    pairs = [(span(x), span(y)) for x, y in zip(a[1:], b[1:], strict=False)]
    return [x[0] <= y[1] and y[0] <= x[1] for x, y in pairs if x and y]


def verdict_faults(text: str) -> list[str]:
    faults = []
    for name, block, prose in BLOCK.findall(text):
        header, rows = table_rows(block)
        if not rows:
            continue
        prose = re.sub(r"\s+", " ", re.sub(r"(?ms)^```.*?^```", "", prose))
        for sentence in re.split(r"(?<=[.;:])\s+(?=[A-Z*(`])", prose):
            bound = BOUND.search(sentence)
            if bound and re.search(r"\bholds\b", sentence):
                minutes = [i for i, h in enumerate(header) if "minute" in h]
                worst = max((top(r[i]) for r in rows for i in minutes), default=0.0)
                if worst > float(bound.group(1)):
                    faults.append(f"{name}: {sentence[:90]}")
                continue
            pair = compared_rows(sentence, rows)
            if len(pair) < 2:
                continue
            apart = overlaps(pair[0], pair[1])
            # "no difference": overlapping ranges leave it unsettled, parted ones refute it
            if NONE.search(sentence):
                if apart and "not settled" not in sentence:
                    faults.append(f"{name}: {sentence[:90]}")
            elif (
                DIFFERENCE.search(sentence) and apart and all(apart) and not HEDGED.search(sentence)
            ):
                faults.append(f"{name}: {sentence[:90]}")
    return faults


def test_no_verdict_beside_a_table_says_more_than_its_ranges():
    faults = [f"{p.name}: {f}" for p in doc_pages() for f in verdict_faults(p.read_text())]
    assert faults == []


TWO_ROWS = """<!-- table:t -->
| cameras | held-out reach, median (range) | minutes a run |
|---|---|---|
| side only | 0.28 (0.20–0.40) | 12–31 |
| side + top | 0.56 (0.20–0.60) | 16–42 |
<!-- /table:t -->
"""


@pytest.mark.parametrize(
    ("prose", "faulty"),
    [
        ("The top camera helps training.", True),
        ("The top camera helps, but the ranges overlap.", False),
        ("The ranges overlap, so the top camera makes no difference.", True),
        ("Whether the top camera makes no difference is not settled.", False),
        ("So the 20-minute bound holds at this budget.", True),
        ("So the 45-minute bound holds at this budget.", False),
    ],
)
def test_a_verdict_its_table_contradicts_is_caught(prose, faulty):
    assert bool(verdict_faults(TWO_ROWS + "\n" + prose + "\n")) is faulty


def test_no_difference_where_the_ranges_part_is_caught():
    parted = TWO_ROWS.replace("0.56 (0.20–0.60)", "0.70 (0.60–0.80)")
    assert verdict_faults(parted + "\nThe top camera makes no difference, not settled.\n") == []
    assert verdict_faults(parted + "\nThe top camera makes no difference.\n")
    assert verdict_faults(parted + "\nThe top camera helps.\n") == []
