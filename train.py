"""Train the pixel DQN: `python train.py lr=0.01 objective=gripper` (Hydra; see README).

The same app as the installed `pixelreach-train`; its configs ship in pixelreach/conf.
"""

from pixelreach.training.app import train

if __name__ == "__main__":
    train()
