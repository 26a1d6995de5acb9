"""The MDP: PixelReach-v0 wires the sim, the camera, the task's rewards and the sim gap."""

from pixelreach.env.env import STEP_SECONDS, PixelReachEnv

__all__ = ["PixelReachEnv", "STEP_SECONDS"]
