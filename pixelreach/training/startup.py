"""Ctrl-C and SIGTERM while a run starts up: recorded, then acted on at safe points.

Raising KeyboardInterrupt from the signal handler at whatever instant the signal lands is not
safe while the libraries load and Hydra composes the config: a library may swallow it (a bare
``except`` around an optional import) and the run goes on as if nothing had been pressed, or
be left half-updated (OmegaConf mid-assignment) and fail with a traceback. So until the
training loop's own handler takes over, a signal is only recorded, and check() raises it where
nothing is half done.
"""

from __future__ import annotations

import signal

SIGNALS = (signal.SIGINT, signal.SIGTERM)
signalled: list[str] = []  # names of the signals received, in order


def record(signum, frame) -> None:
    signalled.append(signal.Signals(signum).name)


def install() -> None:
    """Record SIGINT and SIGTERM from now on (SIGTERM then stops like Ctrl-C), those that
    train.py held back while the package loaded included."""
    for sig in SIGNALS:
        signal.signal(sig, record)
    if hasattr(signal, "pthread_sigmask"):  # POSIX; Windows has no signal masks
        signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)


def check() -> None:
    """Raise KeyboardInterrupt(<signal name>) if a signal has been recorded."""
    if signalled:
        raise KeyboardInterrupt(signalled[0])
