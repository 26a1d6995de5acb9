"""Comments say what the code does: measured results live in docs/ and its data, and the code
names no machine a figure came from."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "pixelreach"
PRESETS = sorted((PACKAGE / "conf").rglob("*.yaml"))
# The benchmark that reports which CPU ran it has to name CPUs; nothing else does.
DESCRIBES_THE_HOST = {PACKAGE / "tools" / "bench_env.py"}
MACHINE = re.compile(r"\b(AVX|EPYC|Xeon|Zen ?\d|Sapphire Rapids|Ryzen)", re.IGNORECASE)
# A run's outcome: "seeds 1 and 2", "4 of 5", "reached 0.92", "held-out at 1,500 episodes".
RESULT = re.compile(r"\bseeds? \d|\b\d of \d\b|\breached\b|\bheld-out at\b", re.IGNORECASE)


def _comments(path: Path) -> list[tuple[int, str]]:
    lines = path.read_text().splitlines()
    return [(i, line.split("#", 1)[1]) for i, line in enumerate(lines, 1) if "#" in line]


@pytest.mark.parametrize("path", PRESETS, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_preset_comment_keeps_no_result(path: Path) -> None:
    found = [
        f"{path.name}:{i}:{text.strip()}" for i, text in _comments(path) if RESULT.search(text)
    ]
    assert not found, "results belong in docs/preset-choices.md:\n" + "\n".join(found)


def test_no_machine_names_in_code() -> None:
    sources = sorted(PACKAGE.rglob("*.py")) + PRESETS
    found = [
        f"{path.relative_to(PACKAGE)}:{i}: {line.strip()}"
        for path in sources
        if path not in DESCRIBES_THE_HOST
        for i, line in enumerate(path.read_text().splitlines(), 1)
        if MACHINE.search(line)
    ]
    assert not found, "\n".join(found)


def test_the_patterns_catch_what_they_are_for() -> None:
    assert RESULT.search("seeds 1 and 2 reached 0.68 held-out")
    assert RESULT.search("4 of 5 touch the tube")
    assert not RESULT.search("gamma: 0.98 per agent step")
    assert MACHINE.search("~35 ms of one AVX2 core") and MACHINE.search("on the EPYC")
