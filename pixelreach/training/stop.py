"""The stop signals once the training loop runs: a flag the loop checks between steps, and the
exception that ends a run with a checkpoint written (training/startup.py covers the start-up)."""

from __future__ import annotations

import contextlib
import signal

from pixelreach.training import startup


class Interrupted(Exception):
    """A stop signal (Ctrl-C, SIGTERM, ...): the run stopped after writing a checkpoint."""


class StopFlag:
    """Turns the stop signals into a flag the loop checks between steps, so a checkpoint is never
    taken halfway through an update. A signal recorded while the run was being set up
    (training/startup.py) is raised as KeyboardInterrupt on entry, once this handler is up."""

    def __init__(self):
        self.raised = False
        self._old = {}

    def __enter__(self):
        for sig in startup.SIGNALS:
            # Outside the main thread (a threaded launcher) no handler can be installed.
            with contextlib.suppress(ValueError):
                self._old[sig] = signal.signal(sig, self._set)
        try:
            startup.check()
        except KeyboardInterrupt:
            self.__exit__()
            raise
        return self

    def _set(self, signum, frame):
        self.raised = True

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)
