"""Stopping a sweep as a whole, and its exit status.

Ctrl-C reaches every process of the sweep; a SIGTERM reaches only the multirun parent, which
passes it on to its job processes as SIGINT. Whoever sees the signal first writes the stop flag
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
    start-up it also interrupts it (once), between jobs it never kills the process, which would
    break the launcher's pool. The training loop's own handler takes over while it runs."""

    def __init__(self):
        self.sweep_dir: Path | None = None
        self.in_job = False
        self.raised = False

    def install(self, sweep_dir: Path) -> None:
        self.sweep_dir = sweep_dir
        for sig in startup.SIGNALS:
            signal.signal(sig, self._on_signal)
        # a job process starts with SIGINT blocked (SweepEnd): from its first job on it stops
        signal.pthread_sigmask(signal.SIG_UNBLOCK, startup.SIGNALS)

    def start(self) -> None:
        self.in_job, self.raised = True, False

    def end(self) -> None:
        self.in_job = False

    def _on_signal(self, signum, frame):
        stop(self.sweep_dir, signum)
        if self.in_job and not self.raised:
            self.raised = True
            raise KeyboardInterrupt(signal.Signals(signum).name)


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

        def wait_for_sigint():
            while True:
                stop_all(signal.sigwait({signal.SIGINT}))

        # SIGINT, sent to the group (Ctrl-C) or to this process alone, stops the sweep at any
        # instant: a thread waits for it here. It is blocked in every other thread, and so in
        # the job processes started from here (a blocked signal survives exec) until their
        # first job takes it (JobSignals.install): an idle job process, which Ctrl-C would
        # kill and so break the launcher's pool, never sees it; a job starting late finds the
        # stop flag written. A handler, not SIG_IGN: an ignored signal is dropped unseen.
        signal.signal(signal.SIGINT, stop_all)
        signal.signal(signal.SIGTERM, stop_all)
        # The standard library's resource tracker unblocks SIGINT after it starts (Python
        # 3.11): started now, before the block, it never starts again to undo it.
        resource_tracker.ensure_running()
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        threading.Thread(target=wait_for_sigint, name="sweep-sigint", daemon=True).start()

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
