"""A trained run as a policy in one line, ``pixelreach.load("<run dir>")``, for any agent: the
run's checkpoint and its saved config are read back (data only, ``weights_only=True``), the
agent is rebuilt for the env the run trained on, and ``act`` plays it greedily."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pixelreach.agent import Agent
from pixelreach.env import PixelReachEnv
from pixelreach.training import agents
from pixelreach.training.config import Config, env_kwargs
from pixelreach.training.episodes import Played, play_greedy


@dataclass
class Policy:
    """A run's trained agent with the config it trained under. Call ``reset()`` at every env
    reset: a frame stack or an LSTM state carries over from one ``act`` to the next."""

    cfg: Config
    """The run's config, as training saved it (env, agent, train)."""
    agent: Agent
    """The agent itself (its networks, its counters)."""
    run_dir: Path
    """The run directory the checkpoint was read from."""
    episodes: int
    """Episodes the run had trained when it wrote the checkpoint."""

    def make_env(self, **overrides: Any) -> PixelReachEnv:
        """The env the run trained on, with any of its keys set otherwise (``sim_gap="mild"``,
        ``render_mode="rgb_array"``): ``PixelReachEnv(**env_kwargs(cfg) | overrides)``."""
        return PixelReachEnv(**env_kwargs(self.cfg) | overrides)

    def reset(self) -> None:
        """A new episode starts: clear the frame stack and the recurrent state."""
        self.agent.begin_greedy_episode()

    def act(self, obs: np.ndarray, greedy: bool = True) -> Any:
        """The action for ``obs``: the policy's own choice (greedy, no exploration, nothing
        learned); ``greedy=False`` explores as in training and draws from the agent's rng."""
        return self.agent.act(obs, greedy=greedy)

    def play(self, env: PixelReachEnv, seed: int | None = None, **options: Any) -> Played:
        """One greedy episode on ``env`` from a reset with ``seed`` (and reset ``options``, a
        placement): its outcome, final distance, length and return, as evaluate.py counts."""
        return play_greedy(env, self.agent, seed=seed, options=options or None)


def load(run: str | Path, device: str = "cpu") -> Policy:
    """The policy of a run directory (or its checkpoint.pt); ValueError in one line naming the
    path where there is none, or it holds NaN (a diverged run), or this version cannot read it."""
    from pixelreach.training.evaluate import EvalError
    from pixelreach.training.evaluate import load as read
    from pixelreach.training.loop import pick_device

    try:
        run_dir, bundle, cfg = read(str(run))
    except EvalError as err:
        raise ValueError(str(err).removeprefix("checkpoint=")) from None
    device = pick_device(device)
    # The agent is built on the env's spaces; the env is closed again, the user makes their own.
    env = PixelReachEnv(**env_kwargs(cfg))
    try:
        agent = agents.restore(bundle, cfg.agent, env, device, cfg.seed)
    finally:
        env.close()
    return Policy(cfg, agent, run_dir, int(bundle["progress"]["episode"]))
