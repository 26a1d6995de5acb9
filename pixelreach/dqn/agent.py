"""The DQN agent: ε-greedy acting, replay, one Huber/TD update per call, exact save/load.

The original agent's bugs are fixed: the head and LSTM are trained, transitions are
(s_t, a_t, r_t, s_{t+1}) from the first step on, terminated transitions don't bootstrap, the
acting LSTM state advances on every step and LSTM training replays sequences, BatchNorm is in
eval mode when acting. agent=dqn_original (dqn/original.py) brings each bug back by overriding
the hooks below. A target network and Double DQN are options; the defaults reproduce the
original's choices otherwise.
"""

from __future__ import annotations

import copy
import dataclasses
from contextlib import nullcontext
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from pixelreach.agent import Agent, UpdatesStopped, register
from pixelreach.budget import Footprint
from pixelreach.dqn import build
from pixelreach.dqn.config import (
    DQNConfig,
    check_env,
    divergence_causes,
    with_renamed_keys,
    without_original_keys,
)
from pixelreach.dqn.footprint import footprint
from pixelreach.dqn.loss import TDLoss
from pixelreach.dqn.network import Hidden
from pixelreach.dqn.sampling import component_batch, uses_components
from pixelreach.dqn.schedule import epsilon_at
from pixelreach.rl.average import PolicyAverage
from pixelreach.rl.frames import FrameStack, live_outputs


@register("dqn")
class DQNAgent(Agent):
    """DQN (optionally DRQN) on any Box(0, 255, (H, W, C), uint8) / Discrete environment, or
    with an MLP in place of the conv trunk on a float (D,) state Box (the state oracle).

    Loop: ``begin_episode(obs)``; then per step ``a = act(obs)``, env.step(a),
    ``observe(a, r, obs', terminated, truncated)``, ``learn()``.
    """

    config_cls = DQNConfig
    loss_cls = TDLoss
    actions = "discrete"  # 2·dof moves: a joint up or down (env.control=position, velocity)
    observations = ("pixels", "state")
    divergence_knobs = ("lr", "agent.grad_clip")

    def __init__(
        self,
        obs_space: gym.spaces.Box,
        action_space: gym.spaces.Discrete,
        cfg: DQNConfig | None = None,
        device: str | torch.device = "cpu",
        seed: int = 0,
    ) -> None:
        if not isinstance(action_space, gym.spaces.Discrete):
            raise ValueError(f"DQNAgent needs a Discrete action space, got {action_space}")
        shape = tuple(obs_space.shape or ())
        image = len(shape) == 3 and obs_space.dtype == np.uint8
        state = len(shape) == 1 and obs_space.dtype == np.float32
        if not (image or state):
            raise ValueError(
                f"DQNAgent needs a uint8 (H, W, C) image or a float32 (D,) state space, "
                f"got {obs_space}"
            )
        self.cfg = (cfg or DQNConfig()).validate()
        self.device = torch.device(device)
        self.seed = int(seed)
        self.n_actions = int(action_space.n)
        self.obs_shape = shape
        # Nothing after init draws from torch, so all later randomness is self.rng's.
        self.online = self._build_online(shape)
        self.online.to(self.device)
        if self.cfg.channels_last and image:  # the frames from _input already have this layout
            self.online.to(memory_format=torch.channels_last)
        c = self.cfg
        self.target = build.frozen_copy(self.online) if c.target_update > 0 else None
        # Greedy episodes' weights: an average of the online ones (cfg.policy_average).
        tau = c.policy_average
        self.average = PolicyAverage({"online": self.online}, tau) if tau else None
        self.loss = self.loss_cls(self.online, self.target, self.cfg, self.device)
        self.optimizer = build.optimizer(self.cfg, self.online)
        self.rng = np.random.Generator(np.random.PCG64(self.seed))
        self.replay = build.replay(c, shape, obs_space.dtype, self.rng)
        self.feed = self.replay  # what begin_episode and observe store into (add_first, add)
        # Whether a random step still runs the network, to move the acting LSTM state.
        self.forward_on_random = c.use_lstm
        self.steps = 0  # non-greedy act() calls over all episodes (drives ε), never reset
        self.updates = 0  # optimizer steps taken
        self._hidden: Hidden | None = None  # the acting LSTM state, carried through an episode
        self._stack = FrameStack(self.cfg.frame_stack)  # the acting stack (frame_stack > 1)

    def _build_online(self, shape: tuple[int, ...]) -> torch.nn.Module:
        return build.online_network(self.cfg, shape, self.n_actions, self.seed)

    # ---------------------------------------------------------------- acting

    @property
    def exploration(self) -> float:
        return self.epsilon

    @property
    def epsilon(self) -> float:
        """The ε the next exploring act() uses."""
        c = self.cfg
        return epsilon_at(self.steps, c.eps_start, c.eps_end, c.eps_decay)

    def _input(self, frames: np.ndarray) -> torch.Tensor:
        """uint8 (..., H, W, C) → float (..., C, H, W) on the device, converted once."""
        return self.loss.input(frames)

    def begin_greedy_episode(self) -> None:
        """Zero the acting LSTM state and frame stack (greedy evaluation episodes, which store
        no replay)."""
        self._hidden = None
        self._stack.reset()

    def begin_episode(self, obs: np.ndarray) -> None:
        """Call at every training env reset: zero the acting LSTM state, start a replay episode.

        Greedy evaluation episodes, which store nothing, call begin_greedy_episode() instead.
        """
        self._hidden = None
        self._stack.reset()
        self.feed.add_first(obs)

    def act(self, obs: np.ndarray, greedy: bool = False) -> int:
        """ε-greedy action for ``obs`` (greedy=True: argmax, no exploration, steps unchanged)."""
        if self.cfg.frame_stack > 1:
            obs = self._stack.push(obs)  # like the LSTM state: advances on every call
        explore = False if greedy else self._explores()
        if explore and not self.forward_on_random:
            return int(self.rng.integers(self.n_actions))
        net = self._acting_net(greedy)
        obs = np.ascontiguousarray(obs)  # torch.from_numpy rejects negative strides
        if not obs.flags.writeable:  # ...and warns on read-only arrays
            obs = obs.copy()
        # inference_mode: no autograd bookkeeping at all (cheaper than no_grad); the same values.
        with torch.inference_mode():
            q, self._hidden = net(self._input(obs[None]), self._hidden)
        if explore:  # LSTM: the state advances on random steps too (the original's did not)
            return int(self.rng.integers(self.n_actions))
        return int(q[0].argmax())

    def _explores(self) -> bool:
        """Whether this exploring step acts at random; counts the step."""
        explore = self.rng.random() < self.epsilon
        self.steps += 1
        return explore

    @property
    def averaged(self) -> torch.nn.Module | None:
        """The averaged copy of the online network that greedy episodes act with, or None."""
        return None if self.average is None else self.average.copies["online"]

    def _acting_net(self, greedy: bool) -> torch.nn.Module:
        """The network that acts, in eval mode: BatchNorm's running statistics (batch 1 works)."""
        net = self.online if self.averaged is None or not greedy else self.averaged
        if net.training:
            net.eval()
        return net

    def observe(
        self,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Store the step's transition (terminated stops bootstrapping; truncated does not)."""
        self.feed.add(action, reward, next_obs, terminated, truncated)

    # -------------------------------------------------------------- learning

    def td_loss(
        self, batch: dict[str, np.ndarray]
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(loss, Q(s, a), target) for a replay batch (TDLoss)."""
        return self.loss(batch)

    def learn(self) -> dict[str, float] | None:
        """``updates_per_step`` optimisation steps, each on its own replay batch, and the last
        one's figures; None until learning may start."""
        c = self.cfg
        if self.steps < c.learning_starts or len(self.replay) < c.batch_size:
            return None
        for i in range(c.updates_per_step):
            if i and self.stop_requested():
                raise UpdatesStopped(f"after {i} of agent.updates_per_step={c.updates_per_step}")
            figures = self._update()
        return figures

    def _update(self) -> dict[str, float]:
        c = self.cfg
        if self.loss.on_sequences:
            batch = self.replay.sample_sequences(c.batch_size, c.seq_len)
        elif uses_components(c):
            batch = component_batch(self.replay, c, self.rng, self.per_beta)
        else:
            batch = self.replay.sample(c.batch_size)
        # BatchNorm batch statistics for the update; the target net is evaluated the same way
        # (its running statistics are never used and are overwritten at every sync).
        for net in (self.online, self.target):
            if net is not None and not net.training:
                net.train()
        # the trunk's health from its own pass over s (frames only; the state's is an MLP)
        watch = live_outputs(self.online.trunk) if len(self.obs_shape) == 3 else nullcontext([])
        with watch as live:
            loss, q_sa, target = self.td_loss(batch)
        if c.prioritized:
            td_error = (target - q_sa.detach()).cpu().numpy()
            self.replay.update_priorities(batch["slots"], td_error)  # type: ignore[attr-defined]
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        build.clip_gradients(c, self.online)
        self.optimizer.step()
        self.updates += 1
        if self.target is not None and self.updates % c.target_update == 0:
            self.sync_target()
        if self.average is not None:  # a BatchNorm copy's statistics: from its own activations
            frames = batch["frames"] if self.loss.on_sequences else batch["obs"]
            self.average.update(lambda net: net.trunk_statistics(self.loss.input(frames)))
        figures = {"loss": loss.item(), "q_mean": q_sa.detach().mean().item()}
        return figures | ({"encoder_live": live[-1].item()} if live else {})

    @property
    def per_beta(self) -> float:
        """The importance-weight exponent now: per_beta annealed linearly to 1 over steps."""
        c = self.cfg
        return c.per_beta + (1.0 - c.per_beta) * min(1.0, self.steps / c.per_beta_steps)

    @classmethod
    def check_env(cls, cfg: DQNConfig, env: Any) -> None:
        check_env(cfg, env)

    @classmethod
    def saved_config(cls, saved: dict[str, Any]) -> dict[str, Any]:
        return with_renamed_keys(without_original_keys(saved))

    @classmethod
    def footprint(cls, cfg: DQNConfig, env: Any) -> Footprint:
        return footprint(cfg, env)

    @classmethod
    def divergence_causes(cls, cfg: DQNConfig, env: Any) -> list[str]:
        return divergence_causes(cfg, env)

    def sync_target(self) -> None:
        """Hard copy of the online network (weights and BatchNorm buffers) into the target."""
        if self.target is not None:
            self.target.load_state_dict(self.online.state_dict())

    # ------------------------------------------------------------ checkpoints

    def state_dict(self) -> dict[str, Any]:
        """A deep copy of everything that shapes future behaviour, for an exact resume.

        Data only (tensors, Python scalars and strings, and containers of them), so that
        torch.load(weights_only=True) reads it back."""
        stack = self._stack.frames  # (k, H, W, C) or None
        state = {
            "cfg": dataclasses.asdict(self.cfg),
            "seed": self.seed,
            "online": self.online.state_dict(),
            "target": None if self.target is None else self.target.state_dict(),
            "averaged": None if self.averaged is None else self.averaged.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "hidden": self._hidden,
            "recent_frames": None if stack is None else torch.from_numpy(stack),
            "steps": self.steps,
            "updates": self.updates,
            "rng": self.rng.bit_generator.state,
        }
        state = copy.deepcopy(state)  # tensors are live references otherwise
        state["replay"] = self.replay.state_dict()  # already a copy
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.online.load_state_dict(state["online"])
        if self.target is not None:
            self.target.load_state_dict(state["target"] or state["online"])
        if self.averaged is not None:  # bundles from before the average: start from the online
            self.averaged.load_state_dict(state.get("averaged") or state["online"])
        self.optimizer.load_state_dict(state["optimizer"])
        hidden = state["hidden"]
        self._hidden = None if hidden is None else tuple(t.to(self.device).clone() for t in hidden)
        recent = state.get("recent_frames")  # absent in bundles from before frame stacking
        self._stack.load(None if recent is None else recent.numpy().copy())
        self.steps = int(state["steps"])
        self.updates = int(state["updates"])
        self.rng.bit_generator.state = state["rng"]  # the replay shares this generator
        self.replay.load_state_dict(state["replay"])
