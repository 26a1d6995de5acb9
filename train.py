"""Train the pixel DQN: `python train.py lr=0.01 objective=gripper` (Hydra; see README).

The same app as the installed `pixelreach-train`; its configs ship in pixelreach/conf.
"""

import sys

if __name__ == "__main__":
    try:
        from pixelreach.training.app import train
    except KeyboardInterrupt:  # Ctrl-C while Python loads the package: one line all the same
        print("error: interrupted (SIGINT) before training started", file=sys.stderr)
        sys.exit(130)
    train()
