"""The typed schema behind pixelreach/conf: Hydra checks types at composition, ``validate``
checks ranges.

The app composes conf/config.yaml onto ``Config``; an unknown key or a value of the wrong type is
refused by Hydra before anything runs, and ``validate`` refuses out-of-range values with one line
naming the key and its bound. The env's fields are ``EnvConfig``'s (pixelreach.env.config) and
the agent's ``AgentConfig``'s: each parameter is declared once, there.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

import torch
from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from pixelreach import checks
from pixelreach.dqn import AgentConfig
from pixelreach.dqn.replay import available_memory_bytes, slots_for
from pixelreach.env.config import EnvConfig

MIN_FRAME = 29  # pixels: three 5x5 stride-2 convolutions need at least this much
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
    progress: bool = True
    """Show a progress bar."""
    repeats: int = 1
    """Seeds trained in this job, seed..seed+repeats-1, each in seed_<n>/; the job returns
    their mean accuracy (for sweepers that should score a setting over several seeds)."""

    def validate(self, prefix: str = "train.") -> TrainConfig:
        checks.integer(f"{prefix}episodes", self.episodes, 1, 10_000_000)
        checks.integer(f"{prefix}checkpoint_every", self.checkpoint_every, 1)
        checks.integer(f"{prefix}video_episodes", self.video_episodes, 0, 100)
        checks.integer(f"{prefix}torch_threads", self.torch_threads, 0, 1024)
        checks.integer(f"{prefix}repeats", self.repeats, 1, 1000)
        return self


@dataclass
class Config:
    seed: int = 0
    """Seeds torch, numpy, the env and the agent."""
    lr: float = 0.01
    """Learning rate (LEARNING_RATE); agent.lr follows it (set lr, not agent.lr)."""
    device: str = "auto"
    """"auto" (cuda when available), "cpu" or "cuda"."""
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self):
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
        self.env.validate("env.")
        self.agent.validate("agent.")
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
        env, agent = self.env, self.agent
        # The DQN needs discrete actions and image observations; torque/state are the lesson's.
        for key, value, ok in (
            ("control", env.control, ("position", "velocity")),
            ("obs", env.obs, ("pixels",)),
        ):
            checks.require(
                f"env.{key}",
                value,
                value in ok,
                f"is for python -m pixelreach.lesson; the DQN takes {' or '.join(ok)}",
            )
        cam = env.camera
        for key in ("width", "height"):
            checks.require(
                f"env.camera.{key}",
                getattr(cam, key),
                getattr(cam, key) >= MIN_FRAME,
                f"must be >= {MIN_FRAME} pixels for the DQN's three convolutions",
            )
        checks.require(
            "agent.seq_len",
            agent.seq_len,
            agent.seq_len <= env.max_steps,
            f"must be <= env.max_steps={env.max_steps} (a sequence lies within an episode)",
        )
        need = slots_for(agent.replay_memory) * cam.width * cam.height * 3
        have = available_memory_bytes()
        checks.require(
            "agent.replay_memory",
            agent.replay_memory,
            have is None or need <= have,
            f"of {cam.width}x{cam.height} frames needs {need / 2**30:.1f} GiB, "
            f"more than the {(have or 0) / 2**30:.1f} GiB available",
        )

    @staticmethod
    def from_dict(saved: dict) -> Config:
        """Rebuild (and re-check) a config saved with dataclasses.asdict."""
        return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(Config), saved))


def run_dir_of(resume: str | None, fresh: str) -> str:
    """Hydra's run dir: a resumed run continues in its own directory."""
    if not resume:
        return fresh
    path = Path(resume).expanduser()
    return str(path.parent if path.suffix == ".pt" else path)


def output_subdir_of(resume: str | None) -> str | None:
    """Hydra's record of a run (.hydra/): written when it starts, kept as it was on resumes."""
    return None if resume else ".hydra"


def stamp() -> str:
    """A run or sweep directory name: the time to the microsecond and the process id, so two
    runs started in the same second never share a directory."""
    return f"{datetime.now():%Y-%m-%d_%H-%M-%S_%f}_{os.getpid()}"


def register() -> None:
    ConfigStore.instance().store(name="schema", node=Config)
    for name, fn in (("run_dir", run_dir_of), ("output_subdir", output_subdir_of)):
        if not OmegaConf.has_resolver(name):
            OmegaConf.register_new_resolver(name, fn)
    if not OmegaConf.has_resolver("stamp"):  # cached: every reader of one config sees one name
        OmegaConf.register_new_resolver("stamp", stamp, use_cache=True)


def validate(cfg: DictConfig) -> Config:
    """The typed, range-checked config; raises ValueError naming the offending key."""
    schema = OmegaConf.structured(Config)
    for key in leaf_keys(cfg):
        # `+agent.gama=0.5` adds a key past the schema's struct flag; refuse it, not ignore it
        checks.require(key, OmegaConf.select(cfg, key), known_key(schema, key), UNKNOWN)
    return OmegaConf.to_object(cfg)


UNKNOWN = "is not a key of the config (python train.py --cfg job lists them)"


def known_key(schema: DictConfig, key: str) -> bool:
    node = schema
    for part in key.split("."):
        if not isinstance(node, DictConfig) or part not in node:
            return False
        node = node._get_node(part)
    return True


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
