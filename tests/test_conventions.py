"""What a user looks for at a repository's root: how to cite it (CITATION.cff, with the report
it reproduces), how to contribute (CONTRIBUTING.md), and a typed package (PEP 561's py.typed,
shipped in the wheel with every config file). The wheel itself is built by test_wheel.py."""

from __future__ import annotations

import fnmatch
import re
from pathlib import Path

import tomllib
import yaml

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_the_citation_names_the_project_its_version_and_the_report():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["version"] == PYPROJECT["project"]["version"]
    assert cff["license"] == PYPROJECT["project"]["license"] and cff["authors"]
    titles = {ref["title"] for ref in cff["references"]}
    assert "Project: Deep RL Arm Manipulation" in titles  # the report, as docs/original.md names it
    assert "RoboND-DeepRL-Project" in titles  # the Udacity template
    assert "*Project: Deep RL Arm Manipulation*" in (ROOT / "docs" / "original.md").read_text()


def test_contributing_at_the_root_points_to_the_guide():
    text = (ROOT / "CONTRIBUTING.md").read_text()
    for link in re.findall(r"\]\(([^)]+)\)", text):
        assert (ROOT / link).is_file(), link
    assert "docs/contributing.md" in text


def shipped(path: Path) -> bool:
    """Whether setuptools' package-data of pyproject.toml takes the file at ``path``."""
    data = PYPROJECT["tool"]["setuptools"]["package-data"]
    for package, patterns in data.items():
        base = ROOT / package.replace(".", "/")
        if base in path.parents:
            rel = path.relative_to(base).as_posix()
            if any(fnmatch.fnmatch(rel, p) and rel.count("/") == p.count("/") for p in patterns):
                return True
    return False


def test_the_package_is_typed_and_every_config_file_ships():
    assert (ROOT / "pixelreach" / "py.typed").is_file() and shipped(
        ROOT / "pixelreach" / "py.typed"
    )
    configs = list((ROOT / "pixelreach" / "conf").rglob("*.yaml"))
    assert configs and [p for p in configs if not shipped(p)] == []


def test_a_default_episode_count_on_a_page_is_the_defaults():
    from pixelreach.training.config import TrainConfig

    pages = [ROOT / "README.md", *(ROOT / "docs").glob("*.md")]
    said = {
        (p.name, m.group(1))
        for p in pages
        for m in re.finditer(r"default (\d[\d,]*)-episode", p.read_text())
    }
    assert {
        (name, n) for name, n in said if int(n.replace(",", "")) != TrainConfig.episodes
    } == set()


def test_the_readme_says_how_to_shorten_a_command_and_how_to_get_a_video():
    readme = (ROOT / "README.md").read_text()
    assert "`train.episodes=20`" in readme and "shortened" in readme
    commands = [
        line for line in readme.splitlines() if line.startswith(".venv/bin/python evaluate.py")
    ]
    assert any("video=true" in line for line in commands)
