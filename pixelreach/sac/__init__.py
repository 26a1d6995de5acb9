"""SAC and TD3 for float Box observations and Box(-1, 1) actions; imports only the shared
agent contract and RL math (pixelreach.agent, pixelreach.rl)."""

from pixelreach.sac.config import OffPolicyConfig, SACConfig, TD3Config
from pixelreach.sac.sac import SACAgent
from pixelreach.sac.td3 import TD3Agent

__all__ = ["OffPolicyConfig", "SACAgent", "SACConfig", "TD3Agent", "TD3Config"]
