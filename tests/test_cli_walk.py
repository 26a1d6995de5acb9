"""The command line in three files (issue 38, point 4): the walk from ``python train.py`` to
``train(cfg)`` runs through at most three modules of its own, all in pixelreach/cli, and the
agent schemas are ordinary classes, with nothing written into a module's globals."""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

from pixelreach.agent import AGENTS
from pixelreach.training import agents

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "pixelreach"

# Run train.py as `python train.py` does, recording the package files whose functions run, and
# stop the process the moment train(cfg) is entered. What the training library imports (its
# config schema, agents, checkpoints, the signal hand-over) is the loop's too, not the
# command line's: those files are left out.
WALK = r"""
import json, os, runpy, sys
import pixelreach.training.loop as loop
package = os.path.dirname(loop.__file__).rpartition(os.sep)[0]
library = {getattr(m, "__file__", None) for m in list(sys.modules.values())}
ran = []
def profile(frame, event, arg):
    code = frame.f_code
    if event != "call" or not code.co_filename.startswith(package):
        return
    if code is loop.train.__code__:
        walk = [f for f in dict.fromkeys(ran) if f not in library]
        with open(os.environ["WALK_OUT"], "w") as out:
            json.dump(walk, out)
        os._exit(0)
    caller = frame.f_back.f_code  # a call made as a package module loads is its import's
    loading = caller.co_name == "<module>" and caller.co_filename.startswith(package)
    if code.co_name != "<module>" and not loading:
        ran.append(code.co_filename)
sys.setprofile(profile)
sys.argv = ["train.py", *sys.argv[1:]]
runpy.run_path("train.py", run_name="__main__")
"""


def test_train_py_reaches_train_through_at_most_three_files_of_cli(tmp_path):
    out = tmp_path / "walk.json"
    args = ["+experiment=debug", "train.episodes=1", f"hydra.run.dir={tmp_path / 'run'}"]
    proc = subprocess.run(
        [sys.executable, "-c", WALK, *args],
        cwd=ROOT,
        env={**os.environ, "WALK_OUT": str(out)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.is_file(), proc.stderr[-2000:]  # train(cfg) was reached
    walk = [Path(f).relative_to(ROOT).as_posix() for f in json.loads(out.read_text())]
    assert walk[0] == "pixelreach/cli/app.py", walk
    assert len(walk) <= 3 and all(f.startswith("pixelreach/cli/") for f in walk), walk


def test_the_cli_package_has_three_modules_and_train_py_enters_it():
    modules = sorted(p.name for p in (PACKAGE / "cli").glob("*.py") if p.name != "__init__.py")
    assert len(modules) <= 3, modules
    shim = ast.parse((ROOT / "train.py").read_text())
    entered = {n.module for n in ast.walk(shim) if isinstance(n, ast.ImportFrom)}
    assert entered == {"pixelreach.cli.app"}


def test_no_module_writes_its_globals_or_answers_unknown_names():
    """A module's names are the ones its source defines: no globals() writes, no classes made
    at run time (make_dataclass), no module-level __getattr__ making names on demand."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "id", None) or getattr(node.func, "attr", None)
            if name in ("globals", "make_dataclass"):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} {name}()")
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name in ("__getattr__", "__dir__"):
                found.append(f"{path.relative_to(ROOT)}:{node.lineno} module {node.name}")
    assert found == []


@pytest.mark.parametrize("kind", agents.kinds())
def test_each_agent_schema_is_a_class_statement_that_names_its_kind(kind):
    cls = agents.config_class(kind)
    assert cls is AGENTS[kind].config_cls  # the agent's own dataclass, nothing made from it
    source = inspect.getsource(cls)  # defined by a `class` statement in a file
    assert source.lstrip().startswith(("class ", "@dataclass"))
    found = importlib.import_module(cls.__module__)
    for part in cls.__qualname__.split("."):  # found by its path, as pickle looks it up
        found = getattr(found, part)
    assert found is cls
    assert {f.name: f.default for f in dataclasses.fields(cls)}["kind"] == kind
    made = cls()
    assert pickle.loads(pickle.dumps(made)) == made and made.kind == kind


def test_an_agent_config_that_does_not_name_its_kind_is_refused_with_the_fix():
    @dataclasses.dataclass
    class Unnamed:
        lr: float = 0.1

    class Toy:
        config_cls = Unnamed

    AGENTS.register("toy_unnamed")(Toy)
    try:
        with pytest.raises(TypeError, match=r'must declare `kind: str = "toy_unnamed"`'):
            agents.config_class("toy_unnamed")
    finally:
        AGENTS.unregister("toy_unnamed")
