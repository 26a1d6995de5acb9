"""Which agent a run trains: the agent's config class, the factory, and the checks that a saved
agent state is sound, all from the registry of pixelreach.agent.

Each agent's hyperparameters are declared once, in its own dataclass (its ``config_cls``), and
that dataclass also declares ``kind: str = "<its registered name>"``: the field that names the
agent inside a saved config, so a checkpoint rebuilds the right dataclass and agent. Hydra stores
each config class as the typed node of its ``agent=<kind>`` choice (training/config.py); the
top-level ``lr`` takes the agent's own default through the ``agent_default`` resolver.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import pixelreach.dqn  # noqa: F401  (registers agent=dqn)
import pixelreach.sac  # noqa: F401  (registers agent=sac, agent=td3)
from pixelreach.agent import AGENTS, Agent
from pixelreach.env.registry import CONTROLS
from pixelreach.training.checkpoint import non_finite

DEFAULT = "dqn"  # what Config() gets in Python; conf/config.yaml's defaults list picks the same


def kinds() -> tuple[str, ...]:
    """The registered agent names, sorted (import order must not change a message)."""
    return tuple(sorted(AGENTS))


def config_class(kind: str) -> type:
    """The config dataclass of agent ``kind``; TypeError when it does not name that kind."""
    cls = AGENTS[kind].config_cls
    declared = {f.name: f.default for f in dataclasses.fields(cls)}.get("kind")
    if declared != kind:  # an agent's whole config is its class: the kind is part of it
        raise TypeError(
            f"agent={kind}: its config class {cls.__qualname__} must declare "
            f'`kind: str = "{kind}"` (it has {declared!r}), so a saved config names its agent'
        )
    return cls


def default_of(agent: Any, key: str) -> Any:
    """The declared default of field ``key`` of an agent config (an instance or its class)."""
    cls = agent if isinstance(agent, type) else type(agent)
    field = {f.name: f for f in dataclasses.fields(cls)}[key]
    return field.default_factory() if field.default is dataclasses.MISSING else field.default


def kind_of(agent_cfg: Any) -> str:
    """The agent kind of a config instance, by its class (its ``kind`` field must agree)."""
    for kind in kinds():
        if type(agent_cfg) is AGENTS[kind].config_cls:
            return kind
    raise TypeError(f"not an agent config: {type(agent_cfg).__name__}")


def agent_class(agent_cfg: Any) -> type[Agent]:
    return AGENTS[kind_of(agent_cfg)]


def as_config(agent_cfg: Any) -> Any:
    """An agent config instance; MISSING (Config() in Python) is the DEFAULT agent's."""
    if isinstance(agent_cfg, str) and agent_cfg == "???":
        return config_class(DEFAULT)()
    kind_of(agent_cfg)  # TypeError for anything but a registered agent's config
    return agent_cfg


def config_for(saved_agent: dict) -> type:
    """The config class of a saved agent config; configs from before the group are the DQN's."""
    kind = saved_agent.get("kind", DEFAULT)
    if kind not in AGENTS:
        raise ValueError(f"agent.kind={kind!r} must be one of {', '.join(kinds())}")
    return config_class(kind)


def node_kind(node_type: type | None) -> str:
    """The kind whose config class a composed config's agent node has (the default if none)."""
    return next((k for k in kinds() if AGENTS[k].config_cls is node_type), DEFAULT)


def make_agent(agent_cfg: Any, env, device: str, seed: int) -> Agent:
    """The agent ``agent_cfg`` describes, for ``env``'s spaces."""
    cls = agent_class(agent_cfg)
    return cls(env.observation_space, env.action_space, agent_cfg, device=device, seed=seed)


def unsound(bundle: dict) -> list[str]:
    """Paths of the non-finite tensors in a checkpoint's agent state, under what that agent
    says must be finite (its whole state, by default)."""
    saved = (bundle.get("config") or {}).get("agent") or {}
    cls = AGENTS.get(saved.get("kind", DEFAULT))
    state = bundle.get("agent") or {}
    return non_finite(cls.checked_tensors(state) if cls is not None else state)


def restore(bundle: dict, agent_cfg: Any, env, device: str, seed: int) -> Agent:
    """The agent of a checkpoint bundle, rebuilt for ``env`` and loaded."""
    agent = make_agent(agent_cfg, env, device, seed)
    agent.load_state_dict(bundle["agent"])
    return agent


def _fits(cls: type[Agent], key: str, value: Any) -> bool:
    if key == "control":  # by the kind of action the mode takes, so a new mode needs no list
        return value in CONTROLS and CONTROLS[value].actions == cls.actions
    return value in cls.observations


def unfit(agent_cfg: Any, key: str, value: Any) -> str | None:
    """Why env.<key>=<value> (control or obs) does not suit the agent, or None if it does."""
    cls, kind = agent_class(agent_cfg), kind_of(agent_cfg)
    if _fits(cls, key, value):
        return None
    others = [k for k in kinds() if _fits(AGENTS[k], key, value)]
    if key == "control":
        ok = [name for name in CONTROLS if _fits(cls, key, name)]
    else:
        ok = list(cls.observations)
    takes = f"agent={kind} takes {' or '.join(ok)}"
    return f"is for agent={'|'.join(others)}; {takes}" if others else takes
