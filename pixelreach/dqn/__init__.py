"""DQN for image observations: network, replay, agent. Imports only the shared agent contract
and RL math (pixelreach.agent, pixelreach.rl)."""

from pixelreach.dqn.agent import DQNAgent
from pixelreach.dqn.config import DQNConfig
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.original import OriginalConfig, OriginalDQNAgent
from pixelreach.dqn.schedule import epsilon_at
from pixelreach.rl.replay import ReplayMemory

__all__ = [
    "DQNConfig",
    "DQNAgent",
    "OriginalConfig",
    "OriginalDQNAgent",
    "QNetwork",
    "ReplayMemory",
    "epsilon_at",
]
