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


def _raise(signum, frame) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


def raise_at_once() -> None:
    """From now on SIGINT and SIGTERM raise KeyboardInterrupt where they land, one recorded
    before first: for a phase that writes nothing until its end (an evaluation)."""
    check()
    for sig in SIGNALS:
        signal.signal(sig, _raise)


def done() -> None:
    """The command's work is written: from here a signal is moot, and ignored, so the
    interpreter's own shutdown (handlers reset to the default) is never killed by one."""
    for sig in SIGNALS:
        signal.signal(sig, signal.SIG_IGN)
