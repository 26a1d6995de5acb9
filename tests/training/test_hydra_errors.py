"""Hydra's errors under every flag, one line each (issue 40, E): the overrides of --cfg, --info,
--help and -m are checked as a run's are, a deletion of part of the config is refused, a
near-miss key is told its neighbour, and a group outside the defaults list is told its +."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pixelreach.cli import app, checks
from pixelreach.training import config, evaluate

ROOT = Path(__file__).resolve().parents[2]
FLAGS = ([], ["--cfg", "job"], ["--info", "config"], ["--help"], ["-m"])
BAD = [
    ("agent.bogus=1", "agent.bogus=1 is not a key of the config"),
    ("lr=abc", "Value 'abc' of type 'str' could not be converted to Float"),
    ("~agent", "~agent: a config key cannot be deleted; choose another option, agent=dqn|"),
    ("~train", "~train: a config key cannot be deleted; set its keys, train.<key>=<value>"),
    ("~env", "~env: a config key cannot be deleted; set its keys, env.<key>=<value>"),
    ("~seed", "~seed: a config key cannot be deleted; set it, seed=<value>"),
    ("~objective", "~objective: a config key cannot be deleted; choose another option"),
    ("train.episode=3", "train.episode=3 is not a key of the config; did you mean train.episodes?"),
    ("agent.gama=0.5", "did you mean agent.gamma?"),
    ("experiment=debug", "experiment is not in the defaults list, so it is added, not overridden"),
]


CASES = [(f, *b) for f in FLAGS[:2] for b in BAD] + [(f, *b) for f in FLAGS[2:] for b in BAD[1:3]]


@pytest.mark.parametrize(
    "flags, arg, expected", CASES, ids=[f"{' '.join(f)} {a}" for f, a, _ in CASES]
)
def test_train_refuses_in_one_line_under_every_flag(flags, arg, expected, tmp_path, monkeypatch):
    config.register()
    monkeypatch.chdir(tmp_path)
    with pytest.raises(checks.Refused) as err:
        checks.prepare([*flags, arg, f"hydra.run.dir={tmp_path / 'run'}"])
    assert expected in str(err.value) and "\n" not in str(err.value)
    assert os.listdir(tmp_path) == []


def test_the_missing_plus_is_shown_as_the_fix(tmp_path, monkeypatch):
    config.register()
    monkeypatch.chdir(tmp_path)
    with pytest.raises(checks.Refused, match=r"not overridden: \+experiment=debug$"):
        checks.prepare(["experiment=debug"])


def test_a_flag_hydra_refuses_is_one_line_not_its_usage():
    with pytest.raises(checks.Refused, match=r"^argument --info/-i: invalid choice") as err:
        checks.prepare(["--info", "agent.bogus=1"])
    assert "usage" not in str(err.value)


def test_the_printing_flags_make_no_run_directory(tmp_path, monkeypatch):
    config.register()
    monkeypatch.chdir(tmp_path)
    argv = ["--cfg", "job", "+experiment=debug", f"hydra.run.dir={tmp_path / 'run'}"]
    assert checks.prepare(argv) == argv
    assert os.listdir(tmp_path) == []


def test_the_run_dir_pin_goes_with_the_overrides_before_a_trailing_flag(tmp_path, monkeypatch):
    config.register()
    monkeypatch.chdir(tmp_path)
    argv = checks.prepare(["+experiment=debug", f"hydra.run.dir={tmp_path / 'r'}", "--run"])
    assert argv[-1] == "--run" and argv[-2].startswith("hydra.run.dir=")


EVAL_BAD = [
    ("episodes=abc", "could not be converted to Integer"),
    ("episode=3", "episode=3: 'episode' is not a key of evaluate; did you mean episodes?"),
    ("~episodes", "~episodes: a config key cannot be deleted; set it, episodes=<value>"),
]


@pytest.mark.parametrize("flags", FLAGS[:4], ids=lambda f: " ".join(f) or "run")
@pytest.mark.parametrize("arg, expected", EVAL_BAD, ids=[a for a, _ in EVAL_BAD])
def test_evaluate_refuses_in_one_line_under_every_flag(flags, arg, expected):
    evaluate.register()
    with pytest.raises(checks.Refused) as err:
        app.check_evaluate([*flags, arg, "checkpoint=/nowhere"])
    assert expected in str(err.value) and "\n" not in str(err.value)


COMMANDS = [
    ["train.py", "--cfg", "job", "~env"],
    ["-m", "pixelreach", "train", "--info", "config", "lr=abc"],
    ["evaluate.py", "--help", "~episodes"],
]


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_every_entry_point_prints_one_line_and_exit_2():
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [
        subprocess.Popen(
            [sys.executable, *c], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE
        )
        for c in COMMANDS
    ]
    for command, proc in zip(COMMANDS, procs, strict=True):
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 2, (command, err)
        assert out == b"" and err.count(b"\n") == 1 and err.startswith(b"error:"), (command, err)
