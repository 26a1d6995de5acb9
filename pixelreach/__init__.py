"""pixelreach: a PyBullet port of the Udacity Deep RL arm, learned from 64x64 frames with a DQN."""

import gymnasium as gym
from gymnasium.envs.registration import WrapperSpec

__version__ = "0.1.0"

if "PixelReach-v0" not in gym.registry:
    gym.register(
        id="PixelReach-v0",
        entry_point="pixelreach.env:PixelReachEnv",
        max_episode_steps=100,  # env.max_steps's default; pixelreach.timelimit keeps them equal
        additional_wrappers=(
            WrapperSpec("AdoptTimeLimit", "pixelreach.timelimit:AdoptTimeLimit", {}),
        ),
    )
