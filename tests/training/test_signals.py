"""A signal at any instant, swept over the delay from start: train, a sweep, evaluate.

Whatever phase the signal lands in (the imports, composing, the preflight, a long update,
training, the held-out evaluation, the videos, a sweep between jobs), and whichever stop signal
it is (training/startup.py: a terminal's HUP, INT and QUIT, a scheduler's TERM, USR1, USR2 and
XCPU), the command ends with one line and a non-zero exit, or had already finished; its
directory can be resumed or used again, and no process of it is left. The default suite sends
a few delays and signals; the slow suite sweeps many of each.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pixelreach.cli import checks, resume
from pixelreach.training.config import register

from .conftest import ROOT

# Start-up takes ~3 s on 2 cores; these runs take a few seconds more.
TRAIN = ["+experiment=debug", "train.episodes=4", "env.max_steps=15", "train.eval_every=2",
         "train.eval_episodes=2", "train.video_episodes=1"]  # fmt: skip
LONG_UPDATES = ["+experiment=debug_sac", "agent.updates_per_step=400", "train.episodes=3"]
SWEEP = ["-m", "+experiment=debug", "train.episodes=2", "env.max_steps=10",
         "train.video_episodes=0", "seed=0,1,2"]  # fmt: skip


# What docs/checkpoints.md promises: every signal that ends a process by default and that a
# terminal, a scheduler or a user sends. Those but SIGINT (these tests' own) and SIGTERM (round
# 2's) are the others.
PROMISED = ["SIGHUP", "SIGINT", "SIGQUIT", "SIGTERM", "SIGUSR1", "SIGUSR2", "SIGXCPU"]
OTHERS = [name for name in PROMISED if name not in ("SIGINT", "SIGTERM")]


def slow_but(cheap: str, names: list[str] = OTHERS) -> list:
    """``names`` as parameters, all but ``cheap`` in the slow suite only."""
    return [n if n == cheap else pytest.param(n, marks=pytest.mark.slow) for n in names]


def left_in_group(pgid: int, grace: float = 10.0) -> list[str]:
    """The processes of group ``pgid`` still there ``grace`` s after its leader ended (a job
    process of a sweep left training, a writer's helper), as ``<pid> <name>``; then killed, so
    that a failing test leaves none behind either."""
    deadline = time.time() + grace
    while True:
        found = []
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                name, rest = stat.read_text().rsplit(")", 1)
            except OSError:
                continue
            fields = rest.split()
            if int(fields[2]) == pgid and fields[0] != "Z":  # a zombie is only a record
                found.append(f"{stat.parent.name} {name.split('(', 1)[1]}")
        if found and time.time() > deadline:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(pgid, signal.SIGKILL)
        if not found or time.time() > deadline:
            return found
        time.sleep(0.1)


def signalled(
    delay: float, *args: str, group: bool = False, sig: str = "SIGINT"
) -> tuple[int, list[str]]:
    """Run ``args`` (train.py or evaluate.py and its overrides), send it ``sig`` after
    ``delay`` s (to its whole process group with ``group``): its exit status and the lines of
    its stderr that are not logging, once no process of it is left."""
    proc = subprocess.Popen(
        [sys.executable, *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own group, as a terminal's job is
    )
    time.sleep(delay)
    if proc.poll() is None:
        if group:  # Ctrl-C (or a closed terminal) reaches the whole group
            os.killpg(proc.pid, getattr(signal, sig))
        else:
            proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=300)
    assert left_in_group(proc.pid) == [], err
    lines = [line for line in err.splitlines() if line.strip() and "][pixelreach][" not in line]
    return proc.returncode, lines


def check_stopped_or_finished(code: int, lines: list[str], finished: bool) -> None:
    if code == 0:
        assert finished and not lines, lines
    else:
        assert code == 130 and len(lines) == 1 and lines[0].startswith("error: "), (code, lines)


def check_usable(run: Path) -> None:
    """A resume of it is accepted, or a new run may start there."""
    register()
    if (run / "checkpoint.pt").exists():
        resume.check(run)
    else:
        checks.prepare([*TRAIN, f"hydra.run.dir={run}"])


def train_case(tmp_path: Path, delay: float, args=TRAIN, sig: str = "SIGINT") -> None:
    run = tmp_path / f"run_{delay}"
    code, lines = signalled(delay, "train.py", *args, f"hydra.run.dir={run}", sig=sig)
    check_stopped_or_finished(code, lines, (run / "results.json").is_file())
    check_usable(run)


def evaluate_case(run: Path, delay: float, sig: str = "SIGINT") -> None:
    before = sorted(p.name for p in run.iterdir())
    code, lines = signalled(delay, "evaluate.py", f"checkpoint={run}", "episodes=30", sig=sig)
    written = sorted(p.name for p in run.iterdir())
    check_stopped_or_finished(code, lines, "eval_clean.json" in written)
    if code != 0:
        assert written == before  # nothing half-written, no temporaries
    else:
        json.loads((run / "eval_clean.json").read_text())
        (run / "eval_clean.json").unlink()


def sweep_case(tmp_path: Path, delay: float, sig: str = "SIGINT", group: bool = True) -> None:
    sweep = tmp_path / f"sweep_{delay}"
    code, lines = signalled(
        delay, "train.py", *SWEEP, f"hydra.sweep.dir={sweep}", group=group, sig=sig
    )
    jobs = sorted(p for p in sweep.glob("*_*") if p.is_dir()) if sweep.is_dir() else []
    check_stopped_or_finished(
        code, lines, len(jobs) == 3 and all((j / "results.json").is_file() for j in jobs)
    )
    if code != 0 and lines[0].startswith("error: sweep stopped"):
        for job in jobs:  # each stopped job resumable, each other one finished or marked
            if (job / "failed.json").is_file() and (job / "checkpoint.pt").exists():
                resume.check(job)


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    run = tmp_path_factory.mktemp("trained") / "run"
    proc = subprocess.run(
        [sys.executable, "train.py", *TRAIN, "train.eval_every=0", f"hydra.run.dir={run}"],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return run


def test_a_signal_while_training_is_one_line_and_leaves_a_usable_dir(tmp_path):
    train_case(tmp_path, 4.5)


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_a_signal_during_a_long_update_is_answered_within_it(tmp_path):
    """400 updates an agent step: the stop is seen between two of them."""
    run = tmp_path / "run"
    t0 = time.perf_counter()
    code, lines = signalled(9.0, "train.py", *LONG_UPDATES, f"hydra.run.dir={run}")
    assert time.perf_counter() - t0 < 30
    check_stopped_or_finished(code, lines, (run / "results.json").is_file())
    check_usable(run)


def test_a_signal_to_evaluate_is_one_line_and_writes_nothing(trained):
    evaluate_case(trained, 4.0)


@pytest.mark.slow  # 13 s; test_sweep_stop.py stops a running sweep in the default suite
def test_ctrl_c_to_a_sweep_starting_up_stops_it(tmp_path):
    sweep_case(tmp_path, 5.0)


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.3, 1.5, 2.5, 3.5, 5.5, 6.5, 8.0, 10.0])
def test_every_delay_train(tmp_path, delay):
    train_case(tmp_path, delay)


@pytest.mark.slow
@pytest.mark.parametrize("delay", [0.5, 2.0, 3.0, 5.0, 6.0])
def test_every_delay_evaluate(trained, delay):
    evaluate_case(trained, delay)


@pytest.mark.slow
@pytest.mark.parametrize("delay", [1.0, 3.0, 4.0, 6.0, 7.0, 8.0, 9.0, 11.0])
def test_every_delay_sweep(tmp_path, delay):
    sweep_case(tmp_path, delay)


# The other stop signals: each is honoured as SIGINT and SIGTERM are, in every command. The
# default suite sends one of them to evaluate (train and a sweep get SIGINT there: their other
# signals cost 30 s of its 5 minutes); the slow suite sends every one, at several delays.


@pytest.mark.parametrize("sig", slow_but("none"))
def test_every_stop_signal_while_training_is_one_line_and_leaves_a_usable_dir(tmp_path, sig):
    train_case(tmp_path, 4.5, sig=sig)


@pytest.mark.parametrize("sig", slow_but("SIGUSR1"))
def test_every_stop_signal_to_evaluate_is_one_line_and_writes_nothing(trained, sig):
    evaluate_case(trained, 4.0, sig=sig)


@pytest.mark.slow
@pytest.mark.parametrize("sig", OTHERS)
@pytest.mark.parametrize("delay", [0.3, 2.5, 6.5])
def test_every_stop_signal_at_every_delay_train(tmp_path, sig, delay):
    train_case(tmp_path, delay, sig=sig)


@pytest.mark.slow
@pytest.mark.parametrize("sig", OTHERS)
@pytest.mark.parametrize("delay", [0.5, 3.0])
def test_every_stop_signal_at_every_delay_evaluate(trained, sig, delay):
    evaluate_case(trained, delay, sig=sig)


# To the parent alone, as a scheduler or a user sends it; a terminal's HUP and QUIT to the group.
SWEEP_CASES = [(sig, False) for sig in OTHERS] + [("SIGHUP", True), ("SIGQUIT", True)]


@pytest.mark.slow
@pytest.mark.parametrize("sig, group", SWEEP_CASES)
@pytest.mark.parametrize("delay", [3.0, 8.0])
def test_every_stop_signal_at_every_delay_sweep(tmp_path, sig, group, delay):
    sweep_case(tmp_path, delay, sig=sig, group=group)
