"""Evaluate a trained run greedily: `python evaluate.py checkpoint=<run dir> episodes=100
sim_gap=true video=true` (the installed `pixelreach-evaluate`; see README)."""

import signal

if __name__ == "__main__":
    # The stop signals (pixelreach/training/startup.py) wait from here until the app's handlers
    # are up: one landing while the libraries load would kill the command with no line, or be
    # swallowed inside a compiled module's import. Which they are is known once the package is
    # imported, so every signal waits until then; the others are given back at once.
    masks = hasattr(signal, "pthread_sigmask")  # POSIX; Windows has no signal masks
    if masks:
        before = signal.pthread_sigmask(signal.SIG_BLOCK, signal.valid_signals())
    from pixelreach.cli.app import evaluate_main, hold_stop_signals

    if masks:
        hold_stop_signals(before)
    evaluate_main()
