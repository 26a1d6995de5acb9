"""Help as a Python and Hydra user expects it: every entry point answers --help with exit 0,
and lists only what can be chosen."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=120
    )


def test_python_m_pixelreach_help_lists_the_commands():
    from pixelreach.__main__ import COMMANDS

    proc = run("-m", "pixelreach", "--help")
    assert proc.returncode == 0, proc.stderr
    assert all(f"  {name}" in proc.stdout for name in COMMANDS)


def test_an_unknown_command_is_one_line_and_exit_2():
    proc = run("-m", "pixelreach", "nope")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "--help" in proc.stderr


def test_train_help_lists_only_groups_a_user_can_choose():
    proc = run("train.py", "--help")
    assert proc.returncode == 0, proc.stderr
    groups = proc.stdout.split("== Configuration groups ==", 1)[1].split("== Config ==", 1)[0]
    listed = {line.split(":", 1)[0] for line in groups.splitlines() if ": " in line}
    assert "agent" in listed and "agent_schema" not in listed
    assert "agent: dqn, dqn_original, sac, td3" in groups  # the registry's names


def test_evaluate_help_lists_its_own_keys_not_trains_groups():
    from omegaconf import OmegaConf

    from pixelreach.training.evaluate import EvalConfig

    proc = run("evaluate.py", "--help")
    assert proc.returncode == 0, proc.stderr
    assert "Configuration groups" not in proc.stdout and "objective:" not in proc.stdout
    assert all(f"{key}:" in proc.stdout for key in OmegaConf.structured(EvalConfig))


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_into_a_log_file_the_progress_is_a_line_per_checkpoint_not_redraws(tmp_path):
    proc = run(
        "train.py", "+experiment=debug", "train.progress=true", f"hydra.run.dir={tmp_path / 'r'}"
    )
    assert proc.returncode == 0, proc.stderr
    assert "\r" not in proc.stderr and "\r" not in proc.stdout  # no bar redraws
    lines = [line for line in proc.stdout.splitlines() if line.startswith("episode ")]
    assert [line.split(":")[0] for line in lines] == ["episode 3/6", "episode 6/6"]


def complete(*app: str, line: str) -> set[str]:
    """What Hydra's bash completion offers for ``line``: the query its shell function runs."""
    env = {**os.environ, "COMP_LINE": line, "COMP_POINT": str(len(line))}
    proc = subprocess.run(
        [*app, "-sc", "query=bash"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    return set(proc.stdout.split())


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_tab_completion_offers_the_agents_for_both_spellings():
    """docs/getting-started.md: `python train.py agent=<TAB>` and `pixelreach-train agent=<TAB>`."""
    agents = {"agent=dqn", "agent=sac", "agent=td3"}
    assert agents <= complete(sys.executable, "train.py", line="python train.py agent=")
    app = Path(sys.executable).with_name("pixelreach-train")
    if not app.is_file():
        pytest.skip(f"no installed {app.name} beside {sys.executable}")
    assert agents <= complete(str(app), line="pixelreach-train agent=")
    assert agents <= complete(str(app), line=".venv/bin/pixelreach-train agent=")


def test_train_help_says_what_it_does_with_examples_and_every_preset():
    proc = run("train.py", "--help")
    assert proc.returncode == 0, proc.stderr
    text = proc.stdout
    assert text.startswith("python train.py trains an agent") and "powered by Hydra" not in text
    examples = text.split("== Examples ==", 1)[1].split("==", 1)[0]
    assert examples.count("python train.py ") >= 3
    presets = text.split("== Presets (+experiment=<name>) ==", 1)[1].split("==", 1)[0]
    listed = {line.split()[0] for line in presets.splitlines() if line.strip()}
    assert listed == {p.stem for p in (ROOT / "pixelreach" / "conf" / "experiment").glob("*.yaml")}
    assert "docs/config-reference.md" in text and len(text.splitlines()) < 60  # not the config


def test_each_command_names_itself_as_it_was_called():
    proc = run("-m", "pixelreach", "evaluate", "--help")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("python -m pixelreach evaluate plays a trained run's policy")
    assert "python evaluate.py" not in proc.stdout
    app = Path(sys.executable).with_name("pixelreach-evaluate")
    if not app.is_file():
        pytest.skip(f"no installed {app.name} beside {sys.executable}")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([str(app), "--help"], capture_output=True, text=True, env=env)
    assert proc.stdout.startswith("pixelreach-evaluate plays") and "evaluate.py" not in proc.stdout


def test_a_near_miss_key_and_a_missing_plus_are_told_their_fix():
    cases = {
        "train.episode=3": "is not a key of the config; did you mean train.episodes?",
        "experiment=debug": "not overridden: +experiment=debug",
    }
    procs = {
        arg: subprocess.Popen(
            [sys.executable, "train.py", arg], cwd=ROOT, stderr=subprocess.PIPE, text=True
        )
        for arg in cases
    }
    for arg, proc in procs.items():
        err = proc.communicate(timeout=120)[1]
        assert proc.returncode == 2 and err.count("\n") == 1 and cases[arg] in err, err


@pytest.mark.parametrize(
    "argv0, app, expected",
    [
        ("/repo/train.py", "train", "python train.py"),
        ("/venv/bin/pixelreach-train", "train", "pixelreach-train"),
        ("/venv/bin/pixelreach-evaluate", "evaluate", "pixelreach-evaluate"),
        ("/x/loky/backend/popen_loky_posix.py", "train", "python train.py"),  # a sweep's worker
        ("/x/loky/backend/popen_loky_posix.py", "evaluate", "python evaluate.py"),
    ],
)
def test_the_name_a_command_gives_itself(argv0, app, expected, monkeypatch):
    from pixelreach.training.config import called_as

    monkeypatch.setattr(sys, "argv", [argv0])
    assert called_as(app) == expected
