"""The stop signals, and what they do while a run starts up: recorded, then acted on at safe
points.

SIGNALS are every signal that ends a process by default and that a terminal (Ctrl-C, Ctrl-\\, a
closed terminal's SIGHUP), a scheduler (Slurm's SIGTERM and its early warning, USR1 or USR2 by
``--signal``; the CPU limit's SIGXCPU) or a user sends: each one stops a command as Ctrl-C does.
SIGKILL and SIGSTOP cannot be caught; SIGPIPE and SIGXFSZ Python ignores itself (a write fails).

Raising KeyboardInterrupt from the signal handler at whatever instant the signal lands is not
safe while the libraries load and Hydra composes the config: a library may swallow it (a bare
``except`` around an optional import) and the run goes on as if nothing had been pressed, or
be left half-updated (OmegaConf mid-assignment) and fail with a traceback. So until the
training loop's own handler takes over, a signal is only recorded, and check() raises it where
nothing is half done.
"""

from __future__ import annotations

import signal

_NAMES = ("SIGHUP", "SIGINT", "SIGQUIT", "SIGTERM", "SIGUSR1", "SIGUSR2", "SIGXCPU")
SIGNALS = tuple(getattr(signal, name) for name in _NAMES if hasattr(signal, name))  # Windows: 2
signalled: list[str] = []  # names of the signals received, in order


def record(signum, frame) -> None:
    signalled.append(signal.Signals(signum).name)


def install() -> None:
    """Record the stop signals from now on (each then stops like Ctrl-C), those held back while
    the package loaded included."""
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
    """From now on a stop signal raises KeyboardInterrupt where it lands, one recorded
    before first: for a phase that writes nothing until its end (an evaluation)."""
    check()
    for sig in SIGNALS:
        signal.signal(sig, _raise)


def done() -> None:
    """The command's work is written: from here a signal is moot, and ignored, so the
    interpreter's own shutdown (handlers reset to the default) is never killed by one."""
    for sig in SIGNALS:
        signal.signal(sig, signal.SIG_IGN)
