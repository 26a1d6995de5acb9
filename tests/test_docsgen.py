"""The package holds what users run; the generators of this repository's pages sit in docsgen/,
beside docs/, and are never installed (tests/test_wheel.py checks the built wheel and sdist)."""

from __future__ import annotations

import ast
import contextlib
import importlib.util
import json
import re
from pathlib import Path

import tomllib
from setuptools import find_packages

from docsgen import tables

ROOT = Path(__file__).resolve().parents[1]
GENERATORS = ("tables", "config_reference", "figures", "tube_pixels", "reproduction")


def test_the_page_generators_are_in_docsgen_and_not_in_the_package():
    for name in (*GENERATORS, "reproduce_page"):
        assert importlib.util.find_spec(f"pixelreach.tools.{name}") is None, name
    for name in GENERATORS:
        assert importlib.util.find_spec(f"docsgen.{name}") is not None, name


def test_setuptools_finds_only_the_package():
    found = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    packages = find_packages(ROOT, **found["packages"]["find"])
    assert "pixelreach.tools" in packages
    assert [p for p in packages if p.split(".")[0] != "pixelreach"] == []


# A path into a docs/ folder: "docs", "docs/data", "docs/x.png" (not a sentence naming one).
DOCS_PATH = re.compile(r"docs(/[\w.*\-/]*)?")


def test_no_module_of_the_package_writes_into_a_docs_folder():
    """A path into docs/ built in the package lands in whichever tree the package sits in (a
    wheel's site-packages, or the current directory): the user tools write where --table says."""
    found = []
    for path in (ROOT / "pixelreach").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            value = node.value if isinstance(node, ast.Constant) else None
            if isinstance(value, str) and DOCS_PATH.fullmatch(value):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} {value!r}")
    assert found == []


def test_nothing_in_the_package_imports_docsgen():
    found = []
    for path in (ROOT / "pixelreach").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            found += [f"{path.name}: {n}" for n in names if n.split(".")[0] == "docsgen"]
    assert found == []


def test_the_committed_pages_tables_are_what_docsgen_renders():
    assert tables.main(["--check"]) == 0


def test_every_data_files_command_names_flags_its_tool_still_takes(capsys):
    """A source such as ``pixelreach-study DIR --table docs/data/NAME.json`` still runs: each
    flag in it is one its tool's --help lists, and a --table names the data file itself."""
    from pixelreach.tools import bench, reproduce, study

    mains = {"pixelreach-study": study.main, "pixelreach-reproduce": reproduce.main}
    tool = re.compile(r"(pixelreach-(?:study|reproduce|bench))((?: [^,;()]+)*)")
    bad, checked = [], 0
    for path in sorted(tables.DATA.glob("*.json")):
        for name, rest in tool.findall(json.loads(path.read_text()).get("source", "")):
            argv = rest.split()[:1] if name == "pixelreach-bench" else []
            with contextlib.suppress(SystemExit):  # --help prints, then exits
                (mains.get(name) or bench.main)([*argv, "--help"])
            helped = capsys.readouterr().out
            flags = re.findall(r"(?<!\S)--[a-z][\w-]*", rest)
            bad += [f"{path.name}: {name} {f}" for f in flags if f not in helped]
            checked += len(flags)
            table = re.search(r"--table (\S+)", rest)
            if table and table.group(1) != f"docs/data/{path.name}":
                bad.append(f"{path.name}: --table {table.group(1)}")
    assert checked > 20 and bad == []
