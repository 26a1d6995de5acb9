"""DQN for image observations: network, replay, agent. Imports nothing else of pixelreach."""

from pixelreach.dqn.agent import DQNAgent
from pixelreach.dqn.config import AgentConfig
from pixelreach.dqn.loss import td_target
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.replay import ReplayMemory
from pixelreach.dqn.schedule import epsilon_at

__all__ = ["AgentConfig", "DQNAgent", "QNetwork", "ReplayMemory", "epsilon_at", "td_target"]
