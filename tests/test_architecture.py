"""docs/architecture.md names every subpackage, top-level module and config group."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = (ROOT / "docs" / "architecture.md").read_text()


def named(word: str) -> bool:
    """``word`` on the page as a whole name (a folder name may continue: hydra/launcher/)."""
    end = "" if word.endswith("/") else r"(?![\w])"
    return re.search(rf"(?<![\w/]){re.escape(word)}{end}", PAGE) is not None


def test_every_subpackage_and_top_level_module_is_on_the_page():
    package = ROOT / "pixelreach"
    subpackages = [p.name + "/" for p in package.iterdir() if (p / "__init__.py").is_file()]
    modules = [p.name for p in package.glob("*.py") if p.name != "__init__.py"]
    missing = [name for name in subpackages + modules if not named(name)]
    assert missing == []


def test_every_module_of_each_subpackage_is_on_the_page():
    package = ROOT / "pixelreach"
    missing = []
    for sub in ("env", "training", "tools"):
        for path in (package / sub).glob("*.py"):
            stem = path.stem
            if stem != "__init__" and not (named(stem) or named(path.name)):
                missing.append(f"{sub}/{path.name}")
    for path in (ROOT / "docsgen").glob("*.py"):  # the page generators, beside the package
        if path.stem != "__init__" and not (named(path.stem) or named(path.name)):
            missing.append(f"docsgen/{path.name}")
    assert missing == []


def test_every_config_group_is_on_the_page():
    conf = ROOT / "pixelreach" / "conf"
    groups = [p.name + "/" for p in conf.iterdir() if p.is_dir() and p.name != "__pycache__"]
    assert [g for g in groups if not named(g)] == []


def test_the_page_names_nothing_that_is_gone():
    package = ROOT / "pixelreach"
    for path in re.findall(r"\b(\w+\.py)\b", PAGE):
        hits = [*package.rglob(path), *ROOT.glob(path), *(ROOT / "tests").rglob(path)]
        hits += [*(ROOT / "docsgen").glob(path)]
        assert hits, f"{path} is on the page but not in the repository"
