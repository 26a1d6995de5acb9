"""The typed schema behind pixelreach/conf: Hydra checks types at composition, ``validate``
checks ranges.

The app composes conf/config.yaml onto ``Config``; an unknown key or a value of the wrong type is
refused by Hydra before anything runs, and ``validate`` refuses out-of-range values with one line
naming the key and its bound. The env's fields are ``EnvConfig``'s (pixelreach.env.config) and
the agent's those of its dataclass (pixelreach.dqn / pixelreach.sac), picked by the ``agent``
group (training/agents.py): each parameter is declared once, there, the agent's ``kind`` too.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import os
import sys
from dataclasses import asdict, dataclass, field, replace
from datetime import datetime
from pathlib import Path
from typing import Any

import torch
from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

from pixelreach import budget, checks
from pixelreach.env.config import EnvConfig
from pixelreach.training import agents

SEED_MAX = 2**32 - 1  # numpy's legacy seeding takes 32-bit seeds


@dataclass
class TrainConfig:
    episodes: int = 300
    """Training episodes (runs, in the report's words)."""
    checkpoint_every: int = 50
    """Checkpoint period (episodes); one is also written at the end and on Ctrl-C."""
    resume: str | None = None
    """A run directory or checkpoint file to continue from."""
    video_episodes: int = 2
    """Greedy episodes recorded at the end (mp4 + TensorBoard frame strips)."""
    torch_threads: int = 0
    """torch intra-op threads; 0 = 1 (fastest for this small net, and safe in parallel sweeps)."""
    keep_heap: bool = True
    """Keep freed memory mapped in the process (glibc's malloc; training/heap.py), so an update's
    large tensors reuse pages instead of faulting in fresh ones: the same numbers, about 1.3x
    the agent steps/s of reach_sac_pixels; false: the system's defaults. Process-wide once set."""
    progress: bool = True
    """Show a progress bar on a terminal; into a log file (stderr not a terminal), one line per
    checkpoint instead of the bar's redraws."""
    eval_every: int = 0
    """Held-out evaluation period (episodes; 0 = none): greedy episodes on a fixed set of target
    placements spanning the task's range, logged as eval/reach_rate and in results.json."""
    eval_episodes: int = 20
    """Placements in the held-out set (greedy episodes per evaluation)."""
    eval_seed: int = 2026
    """Seed of the held-out set's order, apart from the training seeds."""
    curriculum: bool = False
    """Start the training targets in curriculum_start of their range and widen it by
    curriculum_step each time an evaluation on that range reaches curriculum_threshold."""
    curriculum_start: float = 0.25
    """First fraction of the target range trained on (fraction, in (0, 1])."""
    curriculum_step: float = 0.25
    """Widening per passed evaluation (fraction of the range)."""
    curriculum_threshold: float = 0.8
    """Reach rate on the current range that widens it (fraction)."""
    repeats: int = 1
    """Seeds trained in this job, seed..seed+repeats-1, each in seed_<n>/; the job returns
    their mean accuracy (for sweepers that should score a setting over several seeds)."""
    max_minutes: float | None = None
    """Training wall time after which the run ends at the next episode's end, evaluations
    included (minutes; None = no limit): it finishes there as at train.episodes, and
    results.json's stopped_by says which ended it. How far it gets depends on the machine."""

    def validate(self, prefix: str = "train.") -> TrainConfig:
        checks.integer(f"{prefix}episodes", self.episodes, 1, 10_000_000)
        checks.integer(f"{prefix}checkpoint_every", self.checkpoint_every, 1)
        checks.integer(f"{prefix}video_episodes", self.video_episodes, 0, 100)
        checks.integer(f"{prefix}torch_threads", self.torch_threads, 0, 1024)
        checks.integer(f"{prefix}repeats", self.repeats, 1, 1000)
        checks.integer(f"{prefix}eval_every", self.eval_every, 0)
        checks.integer(f"{prefix}eval_episodes", self.eval_episodes, 1, 10_000)
        checks.integer(f"{prefix}eval_seed", self.eval_seed, 0)
        checks.positive(f"{prefix}curriculum_start", self.curriculum_start, 1.0)
        checks.positive(f"{prefix}curriculum_step", self.curriculum_step, 1.0)
        checks.within(f"{prefix}curriculum_threshold", self.curriculum_threshold, 0.0, 1.0)
        if self.max_minutes is not None:  # a year: past it, a limit in minutes means none
            checks.positive(f"{prefix}max_minutes", self.max_minutes, 525_600)
        checks.require(
            f"{prefix}curriculum",
            self.curriculum,
            not self.curriculum or self.eval_every > 0,
            "needs train.eval_every > 0 (its pace is set by the evaluations)",
        )
        return self


@dataclass
class Config:
    seed: int = 0
    """Seeds torch, numpy, the env and the agent."""
    lr: float | None = None
    """Learning rate (per optimizer step); agent.lr follows it (set lr, not agent.lr). Unset, it
    is the chosen agent's own default, declared once in its config dataclass."""
    device: str = "auto"
    """"auto" (cuda when available), "cpu" or "cuda"."""
    env: EnvConfig = field(default_factory=EnvConfig)
    # Any, not one dataclass: the agent group merges in the typed node of its agent (register);
    # a typed default here would refuse the others. Config() in Python gets the DQN.
    agent: Any = MISSING
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self):
        self.agent = agents.as_config(self.agent)
        if self.lr is None:  # Config() in Python: the agent's own default, as the YAML's resolver
            self.lr = self.agent.lr
        elif self.agent.lr == agents.default_of(self.agent, "lr"):
            self.agent.lr = self.lr  # lr set, agent.lr left at its default: it follows
        self.validate()

    def validate(self) -> Config:
        """Every field, and the bounds that come from two parts together; ConfigError otherwise."""
        checks.integer("seed", self.seed, 0, SEED_MAX - self.train.repeats + 1)
        checks.choice("device", self.device, ("auto", "cpu", "cuda"))
        checks.require(
            "device",
            self.device,
            self.device != "cuda" or torch.cuda.is_available(),
            "needs a CUDA device, and torch sees none",
        )
        kind = agents.kind_of(self.agent)
        checks.require(
            "agent.kind", self.agent.kind, self.agent.kind == kind, f"is set by agent={kind}"
        )
        # The agent first: env.gamma follows agent.gamma, and a bad agent.gamma is the user's
        self.agent.validate("agent.")
        self.env.validate("env.")
        self.train.validate()
        # One key each: agent.lr follows lr, and the potential's discount follows agent.gamma.
        checks.require(
            "agent.lr",
            self.agent.lr,
            self.agent.lr == self.lr,
            f"differs from lr={self.lr!r}: set lr, which agent.lr follows",
        )
        checks.require(
            "env.gamma",
            self.env.gamma,
            self.env.gamma == self.agent.gamma,
            f"differs from agent.gamma={self.agent.gamma!r}: set agent.gamma, which it follows",
        )
        self._check_agent_fits_env()
        return self

    def _check_agent_fits_env(self) -> None:
        for key in ("control", "obs"):
            value = getattr(self.env, key)
            why = agents.unfit(self.agent, key, value)
            checks.require(f"env.{key}", value, why is None, why or "")
        cls = agents.agent_class(self.agent)
        cls.check_env(self.agent, self.env)
        budget.check(cls.footprint(self.agent, self.env))

    @staticmethod
    def from_dict(saved: dict) -> Config:
        """Rebuild (and re-check) a config saved with dataclasses.asdict; ``agent.kind`` picks
        the agent's dataclass (configs saved before the group are the DQN's)."""
        base = OmegaConf.structured(Config)
        agent = saved.get("agent", {})
        base.agent = OmegaConf.structured(agents.config_for(agent))
        cls = agents.AGENTS[agent.get("kind", agents.DEFAULT)]  # config_for checked the kind
        saved = {**saved, "agent": cls.saved_config(agent)}
        # train.original_accuracy, before it became agent=dqn_original's original_accuracy
        train = {k: v for k, v in saved.get("train", {}).items() if k != "original_accuracy"}
        printout = saved.get("train", {}).get("original_accuracy", False)
        checks.require("train.original_accuracy", printout, not printout, MOVED)
        return OmegaConf.to_object(OmegaConf.merge(base, {**saved, "train": train}))


def run_dir_of(resume: str | None, fresh: str) -> str:
    """Hydra's run dir: a resumed run continues in its own directory."""
    if not resume:
        return fresh
    path = Path(resume).expanduser()
    return str(path.parent if path.suffix == ".pt" else path)


def output_subdir_of(resume: str | None) -> str | None:
    """Hydra's record of a run (.hydra/): written when it starts, kept as it was on resumes."""
    return None if resume else ".hydra"


def agent_default(key: str, *, _root_: DictConfig) -> Any:
    """``${agent_default:lr}``: the chosen agent's own default of ``key``, read from its class,
    so the top-level lr repeats no number of an agent's."""
    return agents.default_of(OmegaConf.get_type(_root_, "agent"), key)


def called_as(app: str = "train") -> str:
    """How the user called ``app``, for its help and the messages that name it: ``python
    train.py``, ``python -m pixelreach train`` or the console script (``pixelreach-train``);
    ``python <app>.py`` where the process was started otherwise (a sweep's job worker)."""
    name = Path(sys.argv[0]).name
    main = getattr(sys.modules.get("__main__"), "__spec__", None)
    if name.startswith("pixelreach-"):
        if main is not None and main.name == "pixelreach.__main__":  # it renames argv[0]
            return f"python -m pixelreach {name.removeprefix('pixelreach-')}"
        return name
    return (
        f"python {name}" if name in (f"{app}.py", "train.py", "evaluate.py") else f"python {app}.py"
    )


def stamp() -> str:
    """A run or sweep directory name: the time to the microsecond and the process id, so two
    runs started in the same second never share a directory."""
    return f"{datetime.now():%Y-%m-%d_%H-%M-%S_%f}_{os.getpid()}"


def register() -> None:
    """The schema, each registered agent as a choice of the ``agent`` group (its config class,
    placed at ``agent``: the registry is the only list of them, no YAML per agent), and the
    resolvers conf/config.yaml uses."""
    store = ConfigStore.instance()
    store.store(name="schema", node=Config)
    for kind in agents.kinds():
        store.store(group="agent", name=kind, node=agents.config_class(kind), package="agent")
    resolvers = (
        ("run_dir", run_dir_of),
        ("output_subdir", output_subdir_of),
        ("agent_default", agent_default),
        ("called_as", called_as),
    )
    for name, fn in resolvers:
        if not OmegaConf.has_resolver(name):
            OmegaConf.register_new_resolver(name, fn)
    if not OmegaConf.has_resolver("stamp"):  # cached: every reader of one config sees one name
        OmegaConf.register_new_resolver("stamp", stamp, use_cache=True)


def validate(cfg: DictConfig) -> Config:
    """The typed, range-checked config; raises ValueError naming the offending key."""
    node_type = OmegaConf.get_type(cfg, "agent") if "agent" in cfg else None
    kind = agents.node_kind(node_type)
    for key in leaf_keys(cfg):
        # `+agent.gama=0.5` adds a key past the schema's struct flag; refuse it, not ignore it
        value = OmegaConf.select(cfg, key)
        checks.require(key, value, is_key(key, (kind,)), unknown_key(key, (kind,)))
    return OmegaConf.to_object(cfg)


def unknown_key(key: str, kinds: tuple[str, ...] | None = None) -> str:
    """What a key no schema has is told: the new name where an agent of ``kinds`` renamed it
    (its config's ``renamed``), else that it is none, with its nearest key."""
    head, _, rest = key.partition(".")
    for kind in (kinds or (agents.DEFAULT,)) if head == "agent" else ():
        if kind in agents.kinds():
            renamed = getattr(agents.config_class(kind), "renamed", {})
            if rest in renamed:
                new, _, note = renamed[rest]
                return f"was renamed agent.{new}{note}"
    near = difflib.get_close_matches(key, schema_keys(kinds or (agents.DEFAULT,)), n=1, cutoff=0.8)
    hint = f"; did you mean {near[0]}?" if near else ""
    return f"is not a key of the config{hint} ({called_as()} --cfg job lists them)"


def schema_keys(kinds: tuple[str, ...]) -> list[str]:
    """Every dotted key of the Config, with agent.<key> for each of the agent ``kinds``."""
    keys = [k for k in leaf_keys(structured(Config)) if k != "agent"]
    for kind in kinds:
        if kind in agents.kinds():
            keys += [f"agent.{k}" for k in leaf_keys(structured(agents.config_class(kind)))]
    return keys


MOVED = "is agent=dqn_original's agent.original_accuracy now; start the run again with it"


def is_key(key: str, kinds: tuple[str, ...] | None = None) -> bool:
    """Whether ``key`` (dotted) names a field: of the Config, or under agent. of any of the
    agent ``kinds`` (a sweep may choose several)."""
    head, _, rest = key.partition(".")
    if head == "agent" and rest:
        kinds = (agents.DEFAULT,) if kinds is None else kinds
        schemas = [agents.config_class(k) for k in kinds if k in agents.kinds()]
        return any(known_key(structured(s), rest) for s in schemas)
    return known_key(structured(Config), key)


@functools.cache
def structured(schema: type) -> DictConfig:
    """The schema as a read-only node, built once: building one costs tens of ms, and a
    config's every key is checked against it."""
    node = OmegaConf.structured(schema)
    OmegaConf.set_readonly(node, True)
    return node


def known_key(schema: DictConfig, key: str) -> bool:
    return node_at(schema, key) is not None


def node_at(schema: DictConfig, key: str) -> Any:
    """The schema's node at dotted ``key`` (through optional nodes left unset), or None."""
    node = schema
    for part in key.split("."):
        if isinstance(node, DictConfig) and node._is_none():  # an optional node, unset
            ref = node._metadata.ref_type
            node = structured(ref) if is_structured(ref) else None
        if not isinstance(node, DictConfig) or part not in node:
            return None
        node = node._get_node(part)
    return node


def is_node(key: str, kinds: tuple[str, ...] | None = None) -> bool:
    """Whether ``key`` names a node of keys (env, train, env.camera2), not one value."""
    head, _, rest = key.partition(".")
    if head == "agent":
        kinds = (agents.DEFAULT,) if kinds is None else kinds
        schemas = [structured(agents.config_class(k)) for k in kinds if k in agents.kinds()]
        return not rest or any(isinstance(node_at(s, rest), DictConfig) for s in schemas)
    return isinstance(node_at(structured(Config), key), DictConfig)


def is_structured(ref) -> bool:
    return isinstance(ref, type) and dataclasses.is_dataclass(ref)


def leaf_keys(cfg: DictConfig, prefix: str = "") -> list[str]:
    """Dotted keys of ``cfg``'s values, Hydra's own node aside."""
    keys = []
    for key in cfg:
        if not prefix and key == "hydra":
            continue
        node = cfg._get_node(key)
        if isinstance(node, DictConfig) and not node._is_none():
            keys += leaf_keys(node, f"{prefix}{key}.")
        else:
            keys.append(f"{prefix}{key}")
    return keys


def env_kwargs(cfg: Config) -> dict[str, Any]:
    """PixelReachEnv keyword arguments: the env config as plain data."""
    return asdict(cfg.env)


def train_settings(
    saved: TrainConfig, caller: TrainConfig, named: frozenset[str] | None
) -> TrainConfig:
    """A resumed run's train.*: its own, except train.resume and the keys the command line
    named (all of the caller's when ``named`` is None, as for a call from Python)."""
    if named is None:
        return caller
    return replace(saved, **{k: getattr(caller, k) for k in named | {"resume"}}).validate()
