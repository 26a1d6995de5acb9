"""Train the pixel DQN: `python train.py lr=0.01 objective=gripper` (Hydra; see README).

The same app as the installed `pixelreach-train`; its configs ship in pixelreach/conf.
"""

import signal

if __name__ == "__main__":
    # Ctrl-C and SIGTERM wait while the libraries load: one landing inside a compiled module's
    # import can be swallowed or turn into an ImportError. The app takes them once it is up.
    if hasattr(signal, "pthread_sigmask"):  # POSIX; Windows has no signal masks
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
    from pixelreach.cli.app import train

    train()
