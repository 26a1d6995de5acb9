"""A sweep stops as a whole: Ctrl-C (or a closed terminal's SIGHUP) to its process group, or any
stop signal to the multirun parent alone, checkpoints every running job, marks every job not
started, exits non-zero in one line, and leaves no job process behind."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pixelreach.tools.study import summarise
from pixelreach.training import sweep as sweeps

from .test_signals import OTHERS, left_in_group

ROOT = Path(__file__).resolve().parents[2]
# Four jobs two at a time, each long enough to be running when the signal comes.
LONG = ["+experiment=debug", "train.episodes=500", "train.checkpoint_every=1"]
GRID = ["seed=0,1,2,3", "train.video_episodes=0", "hydra.launcher.n_jobs=2"]


def start_sweep(sweep: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "train.py", "-m", *LONG, *GRID, f"hydra.sweep.dir={sweep}"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's job is
    )


# A signal sent to the group, or to the parent alone (which passes it on to its jobs).
HOW = [("SIGINT", "group"), ("SIGHUP", "parent"), ("SIGTERM", "parent"), ("SIGHUP", "group")]
HOW += [(sig, "parent") for sig in OTHERS if sig != "SIGHUP"]


@pytest.mark.slow  # each case trains a sweep for ~20 s: the default suite's 5 minutes
@pytest.mark.parametrize("sig, to", HOW)
def test_a_signal_stops_the_whole_sweep(sig, to, tmp_path):
    sweep = tmp_path / "sweep"
    proc = start_sweep(sweep)
    deadline = time.time() + 180
    while len(list(sweep.glob("*/checkpoint.pt"))) < 2:
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline
        time.sleep(0.05)
    if to == "group":
        os.killpg(proc.pid, getattr(signal, sig))
    else:
        proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=180)
    assert left_in_group(proc.pid) == []  # no job process left training
    assert proc.returncode == 130, err
    lines = [line for line in err.splitlines() if line.startswith("error: ")]
    assert lines == [lines[0]] and "jobs failed" not in lines[0], err
    assert "2 of 4 jobs stopped" in lines[0] and "2 of 4 jobs not started" in lines[0], err
    assert "Traceback" not in err

    jobs = sorted(p for p in sweep.iterdir() if p.is_dir())
    ran = [j for j in jobs if (j / "checkpoint.pt").is_file()]
    assert len(ran) == 2 and not any((j / "results.json").exists() for j in jobs)
    for job in ran:  # checkpointed, resumable
        failed = json.loads((job / "failed.json").read_text())
        assert failed["exit_code"] == 130 and "train.resume=" in failed["error"]
    waiting = [j for j in jobs if j not in ran]
    assert all((j / "not_started.json").is_file() for j in waiting) and len(waiting) == 2
    statuses = sorted(j.status for j in summarise(sweep)["jobs"])
    assert statuses == ["failed", "failed", "not started", "not started"]


def test_the_summary_names_each_unfinished_job_by_why(tmp_path):
    def job(name: str, **files: dict) -> None:
        (tmp_path / name / ".hydra").mkdir(parents=True)
        for stem, body in files.items():
            (tmp_path / name / f"{stem}.json").write_text(json.dumps(body))

    job("0_seed=0", results={"episodes": 5})
    assert sweeps.summary(tmp_path) is None
    job("1_seed=1", failed={"error": "agent.lr=-1.0 must be > 0", "exit_code": 2})
    job("2_seed=2", failed={"error": "interrupted; resume with x", "exit_code": 130})
    job("3_seed=3", not_started={"reason": "stopped"})
    assert sweeps.summary(tmp_path) == (
        "1 of 4 jobs failed: 1_seed=1 (agent.lr=-1.0 must be > 0). "
        "1 of 4 jobs stopped: 2_seed=2 (interrupted; resume with x). "
        "1 of 4 jobs not started: 3_seed=3"
    )
