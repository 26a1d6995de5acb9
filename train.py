"""Train the pixel DQN: `python train.py lr=0.01 objective=gripper` (Hydra; see README).

The same app as the installed `pixelreach-train`; its configs ship in pixelreach/conf.
"""

import signal

if __name__ == "__main__":
    # The stop signals (pixelreach/training/startup.py) wait from here until the app's handlers
    # are up: one landing while the libraries load would kill the command with no line, or be
    # swallowed inside a compiled module's import. Which they are is known once the package is
    # imported, so every signal waits until then; the others are given back at once.
    masks = hasattr(signal, "pthread_sigmask")  # POSIX; Windows has no signal masks
    if masks:
        before = signal.pthread_sigmask(signal.SIG_BLOCK, signal.valid_signals())
    from pixelreach.cli.app import hold_stop_signals, train

    if masks:
        hold_stop_signals(before)
    train()
