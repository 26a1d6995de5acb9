"""The agent contract: what training/ and tools/ may ask of any agent, and the registry of
agents by name. An agent package defines one subclass of Agent, decorated with
``@register("<name>")``; nothing else learns its name.

Per step the loop calls ``act(obs)``, steps the env, ``observe(...)`` and ``learn()``; at an
env reset ``begin_episode(obs)``; before a greedy evaluation episode ``begin_greedy_episode()``. The
whole state is data (``state_dict``), so a checkpoint is read with ``weights_only=True``."""

from __future__ import annotations

import abc
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
import torch

from pixelreach.budget import Footprint
from pixelreach.registry import Registry

AGENTS: Registry[type[Agent]] = Registry("agent")
register = AGENTS.register  # @register("<name>") on an Agent subclass makes agent=<name>


class UpdatesStopped(Exception):
    """A stop asked for (Agent.stop_requested) between two updates of one agent step: the
    agent is partway through the step, a state that must not be saved."""


class Agent(abc.ABC):
    """One learning agent on one env's spaces. Subclasses set the class attributes and write
    the abstract methods; save/load and the soundness check of a saved state come with it."""

    name: ClassVar[str]  # set by @register
    config_cls: ClassVar[type]  # its hyperparameters: a dataclass with validate(prefix)
    # Set by the training loop to its stop flag's reader: an agent whose learn() runs several
    # updates checks it between them and raises UpdatesStopped (a long step answers Ctrl-C).
    stop_requested: Callable[[], bool] = staticmethod(lambda: False)
    actions: ClassVar[str]  # "discrete" or "continuous": the control modes it can drive
    observations: ClassVar[tuple[str, ...]]  # the env.obs kinds it can read
    divergence_knobs: ClassVar[tuple[str, ...]] = ("lr",)  # what to try when it diverges

    cfg: Any
    seed: int
    steps: int  # exploring act() calls, never reset
    updates: int  # gradient updates taken

    @abc.abstractmethod
    def __init__(
        self,
        obs_space: gym.Space,
        action_space: gym.Space,
        cfg: Any = None,
        device: str | torch.device = "cpu",
        seed: int = 0,
    ) -> None: ...

    # ---------------------------------------------------------------- acting

    @abc.abstractmethod
    def begin_episode(self, obs: np.ndarray) -> None:
        """A training episode starts at ``obs`` (reset any per-episode state, start storing)."""

    @abc.abstractmethod
    def begin_greedy_episode(self) -> None:
        """A greedy evaluation episode starts: reset per-episode state, store nothing."""

    @abc.abstractmethod
    def act(self, obs: np.ndarray, greedy: bool = False) -> Any:
        """An action for ``obs``: exploring (counts a step, may draw from the agent's rng) or,
        with greedy=True, the policy's own choice with no draw and no step counted."""

    @property
    @abc.abstractmethod
    def exploration(self) -> float:
        """The current exploration level (ε, α, the action noise), for the logs."""

    # -------------------------------------------------------------- learning

    @abc.abstractmethod
    def observe(
        self, action: Any, reward: float, next_obs: np.ndarray, terminated: bool, truncated: bool
    ) -> None:
        """Store the step just taken (terminated stops bootstrapping; truncated does not)."""

    @abc.abstractmethod
    def learn(self) -> dict[str, float] | None:
        """The update(s) due after a step; its figures ("loss", "q_mean", ...) or None when no
        update ran. A non-finite figure stops the run (training/diverged.py says why)."""

    @classmethod
    def divergence_causes(cls, cfg: Any, env: Any) -> list[str]:
        """Settings of ``cfg`` (with the env's config ``env``) likelier than the learning rate
        to make the loss non-finite."""
        return []

    @classmethod
    def check_env(cls, cfg: Any, env: Any) -> None:
        """Refuse (checks.ConfigError) bounds that come from this agent's config and the env's
        config together; the env's control and obs kinds are checked already."""
        return None

    @classmethod
    def headline(cls, cfg: Any) -> str:
        """The results.json figure a run of ``cfg`` is scored by (its log line, a sweep's
        objective)."""
        return "accuracy_last100"

    @classmethod
    def saved_config(cls, saved: dict[str, Any]) -> dict[str, Any]:
        """This agent's config as a run saved it, in today's keys; checks.ConfigError for one
        that today's keys of this agent cannot say. By default, as saved."""
        return saved

    @classmethod
    def footprint(cls, cfg: Any, env: Any) -> Footprint:
        """What a run of this agent will hold and compute (budget.Footprint), estimated from
        its config and the env's; training refuses one the machine cannot carry. The default
        estimates nothing, so nothing is refused."""
        return Footprint()

    # ----------------------------------------------------------- checkpoints

    @abc.abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """A copy of everything that shapes future behaviour (networks, optimizers, replay,
        counters, rng): tensors, numbers, strings, None and containers of them only."""

    @abc.abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore ``state_dict()``; ValueError when it does not fit this agent."""

    @classmethod
    def checked_tensors(cls, state: dict[str, Any]) -> dict[str, Any]:
        """The parts of a saved state that must be finite for it to be sound: all of it (the
        networks, the optimizers' moments, the replay's rewards, the recurrent state)."""
        return state

    def save(self, path: str | Path) -> None:
        torch.save(self.state_dict(), Path(path))

    @classmethod
    def load(
        cls,
        path: str | Path,
        obs_space: gym.Space,
        action_space: gym.Space,
        cfg: Any = None,
        device: str | torch.device = "cpu",
    ) -> Agent:
        """Rebuild an agent from save(), or from a run's checkpoint.pt (its agent part); ``cfg``
        None uses the saved config. ``pixelreach.load(<run dir>)`` does the rest for a run: the
        agent for the env it trained on, whatever its kind."""
        # On the CPU: load_state_dict moves the network state to the device, and the replay
        # stays in host memory rather than passing through the accelerator's.
        state = torch.load(Path(path), map_location="cpu", weights_only=True)
        if isinstance(state, dict) and "agent" in state and "config" in state:  # a run's
            kind = (state["config"].get("agent") or {}).get("kind", "dqn")
            if kind != cls.name:
                raise ValueError(
                    f"{path} holds an agent={kind} run, not {cls.name}: "
                    f"{AGENTS[kind].__name__ if kind in AGENTS else 'its agent'}.load, or "
                    "pixelreach.load(<run dir>) for any kind"
                )
            state = state["agent"]
        if not isinstance(state, dict) or "cfg" not in state:
            raise ValueError(
                f"{path} is neither an agent's save() nor a run's checkpoint: "
                "pixelreach.load(<run dir>) reads a run"
            )
        cfg = cfg or cls.config_cls(**cls.saved_config(state["cfg"]))
        agent = cls(obs_space, action_space, cfg, device=device, seed=state["seed"])
        agent.load_state_dict(state)
        return agent
