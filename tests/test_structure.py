"""The package's shape: imports flow without a circle, and every module is imported by
another or is an entry point (a console script, a ``python -m`` module, a Gymnasium
registration or Hydra naming it)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import tomllib

PACKAGE = Path(__file__).resolve().parents[1] / "pixelreach"
ROOT = PACKAGE.parent


def modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def imports_of(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The package modules ``name`` imports, at import time or inside a function."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            for alias in node.names:  # `from pkg import module` imports the module
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base)
    # A module's own packages are imported first anyway: no edge to them.
    return {m for m in found if m in known and m != name and not name.startswith(m + ".")}


def graph() -> dict[str, set[str]]:
    known = modules()
    return {name: imports_of(name, path, known) for name, path in known.items()}


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(node: str, path: list[str]) -> list[str] | None:
        state[node] = 1
        for nxt in sorted(edges[node]):
            if state.get(nxt) == 1:
                return path[path.index(nxt) :] + [nxt]
            if nxt not in state and (cycle := visit(nxt, [*path, nxt])):
                return cycle
        state[node] = 2
        return None

    for start in sorted(edges):
        if start not in state and (cycle := visit(start, [start])):
            return cycle
    return None


def entry_points() -> set[str]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    named = {v.split(":")[0] for v in project.get("scripts", {}).values()}
    for group in project.get("entry-points", {}).values():
        named |= {v.split(":")[0] for v in group.values()}
    for name, path in modules().items():
        text = path.read_text()
        if path.name == "__main__.py" or 'if __name__ == "__main__"' in text:
            named.add(name)
        # named in a string: a Gymnasium registration ("module:Class"), Hydra's config module
        named |= set(re.findall(r'"(?:pkg://)?(pixelreach(?:\.\w+)+)(?::\w+)?"', text))
    for shim in ROOT.glob("*.py"):  # train.py, evaluate.py
        named |= imports_of("__shim__", shim, modules())
    for config in (ROOT / "pixelreach" / "conf").rglob("*.yaml"):  # a class Hydra instantiates
        named |= set(re.findall(r"_target_: (pixelreach(?:\.\w+)+)\.\w+", config.read_text()))
    return named


def test_the_package_imports_without_a_circle():
    assert find_cycle(graph()) is None, " -> ".join(find_cycle(graph()))


def test_the_cycle_finder_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]


def test_every_module_is_imported_or_an_entry_point():
    edges, known = graph(), modules()
    used = set().union(*edges.values()) | entry_points()
    # A package counts as used when any module under it is.
    used |= {p for m in used for p in known if m.startswith(p + ".")}
    assert sorted(set(known) - used) == []


def test_the_training_loop_reads_on_one_screen():
    import inspect

    from pixelreach.training.loop import train

    assert len(inspect.getsource(train).splitlines()) <= 40
