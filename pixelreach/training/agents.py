"""Which agent a run trains: the ``agent`` config group's schemas, the factory, and the checks
that a saved agent state is sound, all from the registry of pixelreach.agent.

Each agent's hyperparameters are declared once, in its own dataclass (its ``config_cls``). The
schema of an agent only adds ``kind``, the discriminator that names the agent inside a saved
config, so a checkpoint rebuilds the right dataclass and agent. Hydra stores each schema as the
typed node of its ``agent=<kind>`` choice; the top-level ``lr`` takes the agent's own default
through the ``agent_default`` resolver (training/config.py).
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

from hydra.core.config_store import ConfigStore

import pixelreach.dqn  # noqa: F401  (registers agent=dqn)
import pixelreach.sac  # noqa: F401  (registers agent=sac, agent=td3)
from pixelreach.agent import AGENTS, Agent
from pixelreach.env.registry import CONTROLS
from pixelreach.training.checkpoint import non_finite

DEFAULT = "dqn"  # what Config() gets in Python; conf/config.yaml's defaults list picks the same


def kinds() -> tuple[str, ...]:
    """The registered agent names, sorted (import order must not change a message)."""
    return tuple(sorted(AGENTS))


def schema(kind: str) -> type:
    """The Hydra schema of agent ``kind``: its config dataclass plus ``kind``."""
    return _schema(kind, AGENTS[kind])


@functools.cache  # per class: a name registered again (a test's toy) gets its own schema
def _schema(kind: str, cls: type[Agent]) -> type:
    name = f"{kind.upper()}Schema"
    made = dataclasses.make_dataclass(
        name,
        [("kind", str, dataclasses.field(default=kind))],
        bases=(cls.config_cls,),
        namespace={"__doc__": f"agent={kind}: {cls.__name__}'s config and its kind."},
    )
    made.__module__, made.__qualname__ = __name__, name
    globals()[name] = made  # so pickle (a launcher sending a config) finds the class by name
    return made


def __getattr__(name: str) -> type:
    """``DQNSchema`` and the like by name, made on first use: how pickle finds a schema class
    in a launcher's worker process."""
    for kind in AGENTS:
        if name == f"{kind.upper()}Schema":
            return schema(kind)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def default_of(agent: Any, key: str) -> Any:
    """The declared default of field ``key`` of an agent config (an instance or its class; a
    plain config class or its schema)."""
    cls = agent if isinstance(agent, type) else type(agent)
    field = {f.name: f for f in dataclasses.fields(cls)}[key]
    return field.default_factory() if field.default is dataclasses.MISSING else field.default


def kind_of(agent_cfg: Any) -> str:
    """The agent kind of a schema instance (its class decides; ``kind`` must agree)."""
    for kind in kinds():
        if type(agent_cfg) is schema(kind):
            return kind
    raise TypeError(f"not an agent schema: {type(agent_cfg).__name__}")


def agent_class(agent_cfg: Any) -> type[Agent]:
    return AGENTS[kind_of(agent_cfg)]


def as_schema(agent_cfg: Any) -> Any:
    """The schema instance for an agent config: a plain config dataclass (made in Python) gains
    its ``kind``; MISSING (Config() in Python) is the DEFAULT agent."""
    if isinstance(agent_cfg, str) and agent_cfg == "???":
        return schema(DEFAULT)()
    if any(type(agent_cfg) is schema(kind) for kind in AGENTS):
        return agent_cfg
    for kind, cls in AGENTS.items():
        if type(agent_cfg) is cls.config_cls:
            return schema(kind)(**vars(agent_cfg))
    raise TypeError(f"not an agent config: {type(agent_cfg).__name__}")


def schema_for(saved_agent: dict) -> type:
    """The schema of a saved agent config; configs from before the group are the DQN's."""
    kind = saved_agent.get("kind", DEFAULT)
    if kind not in AGENTS:
        raise ValueError(f"agent.kind={kind!r} must be one of {', '.join(kinds())}")
    return schema(kind)


def node_kind(node_type: type | None) -> str:
    """The kind whose schema a composed config's agent node has (the default when none)."""
    return next((k for k in kinds() if schema(k) is node_type), DEFAULT)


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


def bad_agent_choice(argv: list[str]) -> str | None:
    """One line for an ``agent=<name>`` override naming no agent (Hydra's own is several)."""
    for arg in argv:
        key, sep, value = arg.partition("=")
        if sep and key.lstrip("+~") == "agent":
            for name in value.split(","):  # a -m sweep lists several
                if name not in AGENTS:
                    return f"agent={name!r} must be one of {', '.join(kinds())}"
    return None


def register() -> None:
    """Every registered agent as a choice of Hydra's ``agent`` group: its schema, placed at
    ``agent``. The registry is the only list of them (no YAML per agent)."""
    store = ConfigStore.instance()
    for kind in kinds():
        store.store(group="agent", name=kind, node=schema(kind), package="agent")
