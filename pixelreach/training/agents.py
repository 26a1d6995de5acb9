"""Which agent a run trains: the ``agent`` config group's schemas and the factory.

Each agent's hyperparameters are declared once, in its own dataclass (pixelreach.dqn.config,
pixelreach.sac.config). The schemas here only add ``kind``, the discriminator that names the
agent inside a saved config, so a checkpoint rebuilds the right dataclass and agent. Hydra stores
each schema as a typed node (group ``agent_schema``); conf/agent/<kind>.yaml places it at
``agent`` and sets that agent's default ``lr``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hydra.core.config_store import ConfigStore

from pixelreach.dqn import AgentConfig, DQNAgent
from pixelreach.sac import SACAgent, SACConfig, TD3Agent, TD3Config


@dataclass
class DQNSchema(AgentConfig):
    kind: str = "dqn"
    """Which agent: set by the agent group (agent=dqn|sac|td3), never by hand."""


@dataclass
class SACSchema(SACConfig):
    kind: str = "sac"
    """Which agent: set by the agent group (agent=dqn|sac|td3), never by hand."""


@dataclass
class TD3Schema(TD3Config):
    kind: str = "td3"
    """Which agent: set by the agent group (agent=dqn|sac|td3), never by hand."""


SCHEMAS: dict[str, type] = {"dqn": DQNSchema, "sac": SACSchema, "td3": TD3Schema}
AGENTS: dict[str, type] = {"dqn": DQNAgent, "sac": SACAgent, "td3": TD3Agent}
KINDS = tuple(SCHEMAS)
# What each agent can drive: the DQN picks one of 2*dof discrete moves from camera frames; SAC and
# TD3 output joint torques from the state vector.
FITS = {
    "dqn": {"control": ("position", "velocity"), "obs": ("pixels",)},
    "sac": {"control": ("torque",), "obs": ("state",)},
    "td3": {"control": ("torque",), "obs": ("state",)},
}


def as_schema(agent_cfg: Any) -> Any:
    """The schema instance for an agent config: plain dataclasses (AgentConfig, SACConfig,
    TD3Config, made in Python) gain their ``kind``; MISSING (Config() in Python) is the DQN."""
    if isinstance(agent_cfg, str) and agent_cfg == "???":
        return DQNSchema()
    if type(agent_cfg) in SCHEMAS.values():
        return agent_cfg
    for plain, schema in ((TD3Config, TD3Schema), (SACConfig, SACSchema), (AgentConfig, DQNSchema)):
        if type(agent_cfg) is plain:
            return schema(**vars(agent_cfg))
    raise TypeError(f"not an agent config: {type(agent_cfg).__name__}")


def kind_of(agent_cfg: Any) -> str:
    """The agent kind of a schema instance (its class decides; ``kind`` must agree)."""
    for kind, schema in SCHEMAS.items():
        if type(agent_cfg) is schema:
            return kind
    raise TypeError(f"not an agent schema: {type(agent_cfg).__name__}")


def schema_for(saved_agent: dict) -> type:
    """The schema of a saved agent config; configs from before the group are the DQN's."""
    kind = saved_agent.get("kind", "dqn")
    if kind not in SCHEMAS:
        raise ValueError(f"agent.kind={kind!r} must be one of {', '.join(KINDS)}")
    return SCHEMAS[kind]


def make_agent(agent_cfg: Any, env, device: str, seed: int):
    """The agent ``agent_cfg`` describes, for ``env``'s spaces."""
    cls = AGENTS[kind_of(agent_cfg)]
    return cls(env.observation_space, env.action_space, agent_cfg, device=device, seed=seed)


def exploration(agent) -> float:
    """epsilon for the DQN, alpha (SAC) or the acting noise std (TD3)."""
    return agent.epsilon if isinstance(agent, DQNAgent) else agent.exploration


def bad_agent_choice(argv: list[str]) -> str | None:
    """One line for an ``agent=<name>`` override naming no agent (Hydra's own is several)."""
    for arg in argv:
        key, sep, value = arg.partition("=")
        if sep and key.lstrip("+~") == "agent":
            for name in value.split(","):  # a -m sweep lists several
                if name not in KINDS:
                    return f"agent={name!r} must be one of {', '.join(KINDS)}"
    return None


def register() -> None:
    store = ConfigStore.instance()
    for kind, schema in SCHEMAS.items():
        store.store(group="agent_schema", name=kind, node=schema)
