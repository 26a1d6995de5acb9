"""pixelreach: a PyBullet port of the Udacity Deep RL arm, learned from 64x64 frames with a DQN."""

import gymnasium as gym

__version__ = "0.1.0"

if "PixelReach-v0" not in gym.registry:
    gym.register(id="PixelReach-v0", entry_point="pixelreach.env:PixelReachEnv")
