"""What a finished run leaves and says: no run.lock, its accuracy named for the episodes that
fill the window, and a resume with no episodes left told so in one line, writing nothing."""

from __future__ import annotations

import os

import pytest

from pixelreach.cli import resume
from pixelreach.training.metrics import window_name

from .conftest import TINY, run_cli, tree


def test_the_window_is_named_for_the_episodes_that_fill_it():
    assert window_name("accuracy_last100", 6) == "accuracy_last6"
    assert window_name("accuracy_last100", 100) == "accuracy_last100"
    assert window_name("accuracy_original", 6) == "accuracy_original"


def test_a_released_lock_is_gone_and_a_holder_of_the_old_file_takes_the_new_one(tmp_path):
    resume.hold(tmp_path)
    stale = os.open(tmp_path / resume.LOCK, os.O_RDWR)  # opened by another start meanwhile
    try:
        resume.release(tmp_path)
        assert not (tmp_path / resume.LOCK).exists()
        resume.hold(tmp_path)  # the path anew, not the unlinked file the other start holds
        assert (tmp_path / resume.LOCK).is_file() and resume.is_held_elsewhere(tmp_path) is False
        resume.release(tmp_path)
    finally:
        os.close(stale)
    assert os.listdir(tmp_path) == []


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_a_finished_run_keeps_no_lock_names_its_window_and_an_empty_resume_says_so(tmp_path):
    run = tmp_path / "run"
    proc = run_cli("train.py", *TINY, f"hydra.run.dir={run}")
    assert proc.returncode == 0, proc.stderr
    assert not (run / resume.LOCK).exists()
    assert "accuracy_last2 " in proc.stdout + proc.stderr and "accuracy_last100" not in proc.stdout
    before = tree(run)
    again = run_cli("train.py", f"train.resume={run}")
    assert again.returncode == 0, again.stderr
    assert again.stdout.splitlines() == [
        f"nothing to do: the run {run} already has 2 episodes (train.episodes=2); "
        "raise train.episodes to train it further"
    ]
    assert again.stderr == "" and tree(run) == before
