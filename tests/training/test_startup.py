"""Signals during start-up are recorded, not raised mid-library, and stop the run untrained."""

import os
import re
import signal
import subprocess
import sys
import threading

import pytest

from pixelreach.training import startup
from pixelreach.training.loop import StopFlag


@pytest.fixture
def recording(monkeypatch):
    old = {sig: signal.getsignal(sig) for sig in startup.SIGNALS}
    monkeypatch.setattr(startup, "signalled", [])
    startup.install()
    yield
    for sig, handler in old.items():
        signal.signal(sig, handler)


def test_a_signal_is_recorded_and_raised_only_at_a_check(recording):
    startup.check()  # nothing yet
    os.kill(os.getpid(), signal.SIGTERM)  # a handler that raised would fail the test here
    assert startup.signalled == ["SIGTERM"]
    with pytest.raises(KeyboardInterrupt, match="SIGTERM"):
        startup.check()


def test_a_signal_held_back_while_the_package_loaded_is_recorded_on_install(recording):
    signal.pthread_sigmask(signal.SIG_BLOCK, startup.SIGNALS)  # as train.py does first
    try:
        # To this thread: a process-wide kill could land in another thread (pytest-xdist's).
        signal.pthread_kill(threading.get_ident(), signal.SIGINT)  # blocked: pending
        assert startup.signalled == []
        startup.install()
        assert startup.signalled == ["SIGINT"]
        assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, [])
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, startup.SIGNALS)


def test_the_loops_handler_raises_a_signal_of_the_setup_and_gives_the_handlers_back(recording):
    os.kill(os.getpid(), signal.SIGINT)
    with pytest.raises(KeyboardInterrupt, match="SIGINT"), StopFlag():
        pytest.fail("the loop must not start")
    assert signal.getsignal(signal.SIGINT) is startup.record


def test_without_a_signal_the_loops_handler_takes_over(recording):
    with StopFlag() as stop:
        os.kill(os.getpid(), signal.SIGINT)
        assert stop.raised and startup.signalled == []
    assert signal.getsignal(signal.SIGINT) is startup.record


# A child importing the package sends itself SIGINT the moment gymnasium asks for numpy, and
# says where the interrupt landed: inside gymnasium's import (only partly loaded) or after it.
IMPORT_INTERRUPTED = """
import os, signal, sys

signal.signal(signal.SIGINT, signal.default_int_handler)  # a test worker's child may ignore it

class Interrupter:
    def find_spec(self, name, path=None, target=None):
        if name == "numpy":
            sys.meta_path.remove(self)
            os.kill(os.getpid(), signal.SIGINT)

sys.meta_path.insert(0, Interrupter())
try:
    import pixelreach
    print("never")
except KeyboardInterrupt:
    print("after" if "gymnasium.envs.registration" in sys.modules else "inside")
"""


@pytest.mark.skipif(not hasattr(signal, "pthread_sigmask"), reason="POSIX signal masks")
def test_a_signal_while_the_package_imports_gymnasium_lands_after_that_import():
    child = subprocess.run(
        [sys.executable, "-c", IMPORT_INTERRUPTED], capture_output=True, text=True, timeout=120
    )
    assert child.stdout.strip() == "after", child.stderr


def test_every_signal_a_terminal_or_a_scheduler_sends_is_a_stop_signal():
    from .test_signals import PROMISED

    assert [signal.Signals(s).name for s in startup.SIGNALS] == PROMISED


def test_the_docs_say_what_each_stop_signal_does():
    from .conftest import ROOT

    page = (ROOT / "docs" / "checkpoints.md").read_text()
    rows = re.findall(r"(?m)^\| (SIG[A-Z0-9, ]+) \|", page)
    named = {name.strip() for row in rows for name in row.split(",")}
    assert {signal.Signals(s).name for s in startup.SIGNALS} | {"SIGKILL"} == named
