"""What SAC and TD3 share: acting, storing, the update schedule, target networks, seeding and
exact checkpoints. A subclass builds its networks and writes one gradient update."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
import torch

from pixelreach import checks
from pixelreach.agent import Agent, UpdatesStopped
from pixelreach.budget import Footprint
from pixelreach.rl import polyak_update
from pixelreach.rl.average import PolicyAverage
from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.stacks import row_batch
from pixelreach.sac import checkpoint
from pixelreach.sac.config import OffPolicyConfig
from pixelreach.sac.footprint import footprint
from pixelreach.sac.pixels import PixelInput, check_env, is_frames

Batch = dict[str, torch.Tensor]


def _check_spaces(name: str, obs_space: gym.Space, action_space: gym.Space) -> None:
    state = isinstance(obs_space, gym.spaces.Box) and obs_space.dtype == np.float32
    if not (state or is_frames(obs_space)):
        raise ValueError(
            f"{name} needs a float32 Box state or uint8 (H, W, C) Box frames, got {obs_space}"
        )
    if not isinstance(action_space, gym.spaces.Box) or not (
        np.all(action_space.low == -1.0) and np.all(action_space.high == 1.0)
    ):
        raise ValueError(f"{name} needs a Box(-1, 1) action space, got {action_space}")


class OffPolicyAgent(Agent):
    """Base of SACAgent and TD3Agent, driven like every Agent.

    Loop: ``begin_episode(obs)``; then per step ``a = act(obs)``, env.step(a),
    ``observe(a, r, obs', terminated, truncated)``, ``learn()``.

    Subclasses set the class attributes below and implement _build, _explore_action,
    _greedy_action, _update, _fast_update and exploration.
    """

    config_cls: ClassVar[type[OffPolicyConfig]]
    actions = "continuous"  # joint torques in [-1, 1] of each joint's limit
    # the state first, the papers' (and the kind a check of the defaults picks): the papers'
    # replay of 10^6 transitions does not fit a machine as frames
    observations = ("state", "pixels")
    _NETS: ClassVar[tuple[str, ...]]  # attribute names of the nn.Modules to checkpoint
    _OPTIMIZERS: ClassVar[tuple[str, ...]]
    _TENSORS: ClassVar[tuple[str, ...]] = ()  # learned tensors outside modules (log alpha)

    def __init__(
        self,
        obs_space: gym.spaces.Box,
        action_space: gym.spaces.Box,
        cfg: OffPolicyConfig | None = None,
        device: str | torch.device = "cpu",
        seed: int = 0,
    ) -> None:
        name = type(self).__name__
        _check_spaces(name, obs_space, action_space)
        cfg = self.config_cls() if cfg is None else cfg
        if not isinstance(cfg, self.config_cls):
            raise ValueError(f"{name} needs a {self.config_cls.__name__}, got {type(cfg).__name__}")
        self.cfg = cfg.validate()
        self.device = torch.device(device)
        self.seed = int(seed)
        self.frame_shape = tuple(int(d) for d in obs_space.shape)  # as the replay stores it
        self.obs_shape = self.frame_shape  # as the networks read it: from pixels, a stack
        self.action_shape = tuple(int(d) for d in action_space.shape)
        self.act_dim = math.prod(self.action_shape)
        # Weight init from the seed without touching the caller's global torch RNG; every later
        # torch draw uses self.generator, every numpy draw self.rng.
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(self.seed)
            self.pixels: PixelInput | None = None
            if is_frames(obs_space):  # the encoder first: the critic's optimizer trains it too
                self.pixels = PixelInput(self.obs_shape, self.cfg, self.device)
                self.obs_shape = self.pixels.stack_shape  # the stacks the networks read
            # what the actor and critics read: the encoder's features, or the flat state
            self.obs_dim = self.cfg.feature_dim if self.pixels else math.prod(self.obs_shape)
            self._build(self.obs_dim, self.act_dim)
        encoder = self.pixels.encoder if self.pixels else None
        tau = self.cfg.policy_average
        acting = {"actor": self.actor} | ({"encoder": encoder} if encoder else {})
        self.average = PolicyAverage(acting, tau) if tau else None
        self.generator = torch.Generator(device=self.device)
        self.generator.manual_seed(self.seed)
        self.rng = np.random.Generator(np.random.PCG64(self.seed))
        # Frames (or states) stored once; rows drawn in write order, an n-step row once its
        # window is complete, its rewards summed from the float64 rewards as given.
        self.replay = ReplayMemory(
            self.cfg.replay_size,
            self.frame_shape,
            self.rng,
            dtype=np.uint8 if self.pixels else np.float32,
            action_shape=self.action_shape,
            action_dtype=np.float32,
            reward_dtype=np.float64,
            rows=True,
            window=self.cfg.n_step,
        )
        self.steps = 0  # non-greedy act() calls, never reset
        self.updates = 0  # gradient updates (critic steps) taken

    @classmethod
    def footprint(cls, cfg: OffPolicyConfig, env: Any) -> Footprint:
        return footprint(cfg, env)

    @classmethod
    def check_env(cls, cfg: OffPolicyConfig, env: Any) -> None:
        check_env(cfg, env)
        checks.within_episode("agent.n_step", cfg.n_step, env.max_steps)

    def _critic_parameters(self) -> list[torch.Tensor]:
        """What the critic's optimizer trains: the critics, and from pixels the encoder."""
        encoder = self.pixels.encoder.parameters() if self.pixels else ()
        return [*self.critic.parameters(), *encoder]

    def _update_critic_targets(self) -> None:
        """The target critics (and the target encoder) follow the online ones."""
        polyak_update(self.critic_target, self.critic, self.cfg.tau)
        if self.pixels:
            self.pixels.update_target()

    def _modules(self) -> dict[str, torch.nn.Module]:
        """Every network a checkpoint holds, by name."""
        nets = {n: getattr(self, n) for n in self._NETS}
        nets |= self.average.modules() if self.average else {}
        return nets | (self.pixels.modules() if self.pixels else {})

    # ------------------------------------------------------------ subclass API

    def _build(self, obs_dim: int, act_dim: int) -> None:
        """Create the networks on self.device and their optimizers (seeded by the caller)."""
        raise NotImplementedError

    def _explore_action(self, obs: torch.Tensor) -> np.ndarray:
        """An exploring action for a (1, obs_dim) observation, once learning has started."""
        raise NotImplementedError

    def _greedy_action(self, actor: torch.nn.Module, obs: torch.Tensor) -> torch.Tensor:
        """``actor``'s noise-free action (1, act_dim): the online actor's or its average's."""
        raise NotImplementedError

    def _update(self, batch: Batch, report: bool) -> dict[str, float]:
        """One gradient update on ``batch`` by autograd; self.updates already counts it. Its
        figures (losses, ...) only when ``report``: learn() returns only its last update's."""
        raise NotImplementedError

    # _update with hand-written gradients (sac/fast.py), bit for bit the same: agent.backward
    _fast_update: ClassVar[Callable[[OffPolicyAgent, Batch, bool], dict[str, float]]]

    # ------------------------------------------------------------------ acting

    def _obs_tensor(self, obs: np.ndarray, encoder: torch.nn.Module | None = None) -> torch.Tensor:
        """What the networks read for one observation (1, obs_dim): the flat state, or the
        features of a stack (from ``encoder``, the online encoder when None)."""
        if self.pixels:
            return self.pixels.encode(np.asarray(obs)[None], encoder)
        flat = np.asarray(obs, dtype=np.float32).reshape(1, self.obs_dim)
        return torch.tensor(flat, device=self.device)  # a copy: read-only arrays are fine

    def _to_action(self, action: torch.Tensor) -> np.ndarray:
        return action.cpu().numpy().reshape(self.action_shape).astype(np.float32)

    def begin_greedy_episode(self) -> None:
        """A greedy episode starts: from pixels, its frame stack starts afresh."""
        if self.pixels:
            self.pixels.reset()

    def _stored(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` as the replay stores it: a uint8 frame, or a float state."""
        if self.pixels:
            return np.asarray(obs, np.uint8)
        return np.array(obs, dtype=np.float32).reshape(self.frame_shape)

    def begin_episode(self, obs: np.ndarray) -> None:
        """Call at every training env reset; greedy evaluation episodes need not. An episode
        left unfinished (no terminated or truncated step) ends as truncated where it stopped."""
        frame = self._stored(obs)
        self.replay.add_first(frame)
        if self.pixels:
            self.pixels.stack.reset()
            self.pixels.stack.push(frame)

    def act(self, obs: np.ndarray, greedy: bool = False) -> np.ndarray:
        """An action in [-1, 1] for ``obs``: uniform random for the first learning_starts
        steps, then the policy with exploration noise. greedy=True: the noise-free policy (the
        averaged one with agent.policy_average), no random draws, steps unchanged."""
        if greedy:
            stack = self.pixels.greedy_stack(obs) if self.pixels else obs
            copies = self.average.copies if self.average else {"actor": self.actor}
            actor, encoder = copies["actor"], copies.get("encoder")
            with torch.inference_mode():
                features = self._obs_tensor(stack, encoder)
                return self._to_action(self._greedy_action(actor, features))
        if self.pixels:
            obs = self.pixels.training_stack(obs, self.replay.open)
        random_phase = self.steps < self.cfg.learning_starts
        self.steps += 1
        if random_phase:
            return self.rng.uniform(-1.0, 1.0, self.action_shape).astype(np.float32)
        with torch.inference_mode():  # no autograd bookkeeping at all when acting
            return self._explore_action(self._obs_tensor(obs))

    def observe(
        self,
        action: np.ndarray,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Store the step's transition (terminated stops bootstrapping; truncated does not)."""
        if not self.replay.open:
            raise RuntimeError("observe() before begin_episode() of this episode")
        frame = self._stored(next_obs)
        self.replay.add(action, reward, frame, terminated, truncated)
        if self.pixels and not (terminated or truncated):
            self.pixels.stack.push(frame)

    # ---------------------------------------------------------------- learning

    def _sample(self) -> Batch:
        """A replayed batch as the networks read it: from pixels, obs holds the online
        encoder's features (with their graph: the critic's loss trains the encoder) and
        next_obs the target encoder's."""
        c = self.cfg
        stack = c.frame_stack if self.pixels else 1
        batch = row_batch(self.replay, c.batch_size, stack, c.n_step, c.gamma)
        frames = {"obs", "next_obs"} if self.pixels else set()
        out = {k: torch.from_numpy(v).to(self.device) for k, v in batch.items() if k not in frames}
        if self.pixels:
            out["obs"], out["next_obs"] = self.pixels.features(
                batch["obs"], batch["next_obs"], self.rng
            )
        for key in ("obs", "next_obs", "action"):  # the networks see flat vectors
            out[key] = out[key].flatten(1)
        return out

    def _discount(self, batch: Batch) -> float | torch.Tensor:
        """What V(s') is discounted by: gamma, or each n-step row's own gamma ** k. SAC's soft
        target adds the entropy bonus at the bootstrap state only: the steps inside a window
        count their rewards alone, as DrQ-v2 (a deterministic actor) and most n-step SAC do."""
        return batch.get("discount", self.cfg.gamma)

    def learn(self) -> dict[str, float] | None:
        """updates_per_step gradient updates; the last one's metrics ("loss": critic loss,
        "q_mean", ...), or None until learning starts."""
        c = self.cfg
        if self.steps < c.learning_starts or len(self.replay) < c.batch_size:
            return None
        metrics: dict[str, float] = {}
        for i in range(c.updates_per_step):
            if i and self.stop_requested():
                raise UpdatesStopped(f"after {i} of agent.updates_per_step={c.updates_per_step}")
            batch = self._sample()
            self.updates += 1
            update = self._fast_update if c.backward == "manual" else self._update
            metrics = update(batch, report=i == c.updates_per_step - 1)
            if self.average:
                self.average.update()
        if metrics and self.pixels:  # the trunk's health, beside the losses
            metrics["encoder_live"] = self.pixels.live.item()
        return metrics

    # ------------------------------------------------------------- checkpoints

    def state_dict(self) -> dict[str, Any]:
        """A deep copy of everything that shapes future behaviour, for an exact resume: only
        tensors, Python scalars/str/None and containers of them, so
        torch.load(..., weights_only=True) reads it back (sac/checkpoint.py)."""
        return checkpoint.agent_state(self)

    def load_state_dict(self, state: dict[str, Any]) -> None:
        checkpoint.load_agent_state(self, state)
