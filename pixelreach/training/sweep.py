"""Stopping a sweep as a whole, and its exit status.

Ctrl-C (or a closed terminal's SIGHUP) reaches every process of the sweep; a stop signal sent
to the multirun parent alone (SIGTERM, Slurm's USR1, ..., training/startup.py) is passed on to
its job processes as SIGINT. Whoever sees the signal first writes the stop flag
(<sweep dir>/stopped): a running job checkpoints and stops (failed.json, resumable), a job that
has not started yet writes not_started.json instead of training, and the parent, once the
launcher has gone through every job, ends with one line and a non-zero exit, as it does when
any job failed.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import threading
from multiprocessing import resource_tracker
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from pixelreach.training import startup
from pixelreach.training.files import write_json, write_text

FLAG = "stopped"
NOT_STARTED = "not_started.json"
INTERRUPTED = 130  # the exit status of a run stopped by a signal, as a shell gives Ctrl-C
REFUSED = 2  # the exit status of a job refused before it ran (bad input, a locked run)


def stop(sweep_dir: Path, signum: int) -> None:
    if not (sweep_dir / FLAG).exists():
        write_text(f"{signal.Signals(signum).name}\n", sweep_dir / FLAG)


def stopped(sweep_dir: Path) -> bool:
    return (sweep_dir / FLAG).exists()


def mark_not_started(job_dir: Path) -> None:
    """No score: the job never ran (run_job returns None for it)."""
    write_json({"reason": "the sweep was stopped before this job started"}, job_dir / NOT_STARTED)


class JobSignals:
    """In a job process (reused for several jobs): a signal stops the sweep; during a job's
    start-up it is also recorded, to stop that job where its start-up checks (as a single
    run's, training/startup.py); between jobs it never kills the process, which would break the
    launcher's pool. The training loop's own handler takes over while it runs. Never raised
    where it lands: a second signal (a terminal's SIGHUP, then the parent's SIGINT) landing
    while the job writes its failure would end the job process's task with it."""

    def __init__(self):
        self.sweep_dir: Path | None = None
        self.in_job = False

    def install(self, sweep_dir: Path) -> None:
        self.sweep_dir = sweep_dir
        for sig in startup.SIGNALS:
            signal.signal(sig, self._on_signal)
        # a job process starts with them blocked (SweepEnd): from its first job on it stops
        signal.pthread_sigmask(signal.SIG_UNBLOCK, startup.SIGNALS)

    def start(self) -> None:
        startup.signalled.clear()  # one before this job wrote the stop flag, which it reads
        self.in_job = True

    def end(self) -> None:
        self.in_job = False

    def _on_signal(self, signum, frame):
        stop(self.sweep_dir, signum)
        if self.in_job:
            startup.record(signum, frame)


JOB = JobSignals()


def children() -> list[int]:
    """This process's child processes (the launcher's job processes), from /proc."""
    me, found = os.getpid(), []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        if ppid == me:
            found.append(int(stat.parent.name))
    return found


def summary(sweep_dir: Path) -> str | None:
    """One line naming the jobs that did not finish, by why (failed, stopped with a checkpoint
    to resume from, not started), or None when every job finished."""
    jobs = sorted(p for p in sweep_dir.iterdir() if (p / ".hydra").is_dir())
    unfinished: dict[str, list[str]] = {"failed": [], "stopped": [], "not started": []}
    for job in jobs:
        if (job / NOT_STARTED).is_file():
            unfinished["not started"].append(job.name)
        elif (job / "failed.json").is_file():
            failure = json.loads((job / "failed.json").read_text())
            why = "stopped" if failure.get("exit_code") == INTERRUPTED else "failed"
            unfinished[why].append(f"{job.name} ({failure.get('error', why)})")
    parts = [
        f"{len(names)} of {len(jobs)} jobs {why}: " + "; ".join(names)
        for why, names in unfinished.items()
        if names
    ]
    return ". ".join(parts) or None


class SweepEnd(Callback):
    """Registered in conf/config.yaml; runs in the multirun parent."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        startup.check()  # a Ctrl-C while Hydra composed the sweep: no job starts
        sweep_dir = Path(str(config.hydra.sweep.dir))

        def stop_all(signum, frame=None):
            stop(sweep_dir, signum)
            for pid in children():  # the jobs take SIGINT as their stop, as from Ctrl-C
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGINT)

        def wait_for_a_signal():
            while True:
                stop_all(signal.sigwait(startup.SIGNALS))

        # A stop signal, sent to the group (Ctrl-C, SIGHUP) or to this process alone, stops
        # the sweep at any instant: a thread waits for it here. They are blocked in every other
        # thread, and so in the job processes started from here (a blocked signal survives
        # exec) until their first job takes them (JobSignals.install): an idle job process,
        # which the signal would kill and so break the launcher's pool, never sees one; a job
        # starting late finds the stop flag written. A handler, not SIG_IGN: an ignored signal
        # is dropped unseen; and one landing in a thread started before the block runs it.
        for sig in startup.SIGNALS:
            signal.signal(sig, stop_all)
        signal.pthread_sigmask(signal.SIG_BLOCK, startup.SIGNALS)
        # The standard library's resource tracker, shared by the job processes, ignores SIGINT
        # and SIGTERM, and takes the others blocked from here (a closed terminal's SIGHUP would
        # kill it); started, it unblocks SIGINT and SIGTERM here (Python 3.11), so the block
        # is made again. Running now, it never starts again to undo it.
        resource_tracker.ensure_running()
        signal.pthread_sigmask(signal.SIG_BLOCK, startup.SIGNALS)
        threading.Thread(target=wait_for_a_signal, name="sweep-signals", daemon=True).start()

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(str(config.hydra.sweep.dir))
        if not sweep_dir.is_dir():
            return
        line = summary(sweep_dir)
        if stopped(sweep_dir):
            print(f"error: sweep stopped; {line or 'no job failed'}", file=sys.stderr)
            sys.exit(INTERRUPTED)
        if line:
            print(f"error: {line}", file=sys.stderr)
            sys.exit(1)
