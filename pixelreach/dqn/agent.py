"""The DQN agent: ε-greedy acting, replay, one Huber/TD update per call, exact save/load.

The original agent's bugs are fixed by default: the head and LSTM are trained, transitions are
(s_t, a_t, r_t, s_{t+1}) from the first step on, terminated transitions don't bootstrap, the
acting LSTM state advances on every step and LSTM training replays sequences, BatchNorm is in
eval mode when acting. Each bug comes back with an AgentConfig switch (lazy_head,
late_transitions, bootstrap_terminal, lstm_greedy_only, bn_train_acting). A target network and
Double DQN are options; the defaults reproduce the original's choices otherwise.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.dqn.augment import random_shift
from pixelreach.dqn.config import AgentConfig
from pixelreach.dqn.network import Hidden, QNetwork
from pixelreach.dqn.per import PrioritizedReplay
from pixelreach.dqn.quirks import LateTransitions, init_like_torch_0_3
from pixelreach.dqn.replay import ReplayMemory
from pixelreach.dqn.sampling import build_batch, stack_frames
from pixelreach.dqn.schedule import epsilon_at


def td_target(
    reward: torch.Tensor, terminated: torch.Tensor, next_value: torch.Tensor, gamma: float
) -> torch.Tensor:
    """r + γ·(1 − terminated)·V(s'): terminated transitions don't bootstrap, truncated do."""
    return reward + gamma * (~terminated).to(reward.dtype) * next_value


class DQNAgent:
    """DQN (optionally DRQN) on any Box(0, 255, (H, W, C), uint8) / Discrete environment.

    Loop: ``begin_episode(obs)``; then per step ``a = act(obs)``, env.step(a),
    ``observe(a, r, obs', terminated, truncated)``, ``learn()``.
    """

    def __init__(
        self,
        obs_space: gym.spaces.Box,
        action_space: gym.spaces.Discrete,
        cfg: AgentConfig | None = None,
        device: str | torch.device = "cpu",
        seed: int = 0,
    ) -> None:
        if not isinstance(action_space, gym.spaces.Discrete):
            raise ValueError(f"DQNAgent needs a Discrete action space, got {action_space}")
        shape = tuple(obs_space.shape or ())
        if len(shape) != 3 or obs_space.dtype != np.uint8:
            raise ValueError(f"DQNAgent needs a uint8 (H, W, C) image space, got {obs_space}")
        self.cfg = (cfg or AgentConfig()).validate()
        self.device = torch.device(device)
        self.seed = int(seed)
        self.n_actions = int(action_space.n)
        self.obs_shape = shape
        h, w, c = shape
        # Seed the weight init without touching the caller's global torch RNG; nothing after
        # init draws from torch, so all later randomness is self.rng's.
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(self.seed)
            self.online = QNetwork(
                (c * self.cfg.frame_stack, h, w),
                self.n_actions,
                self.cfg.use_lstm,
                self.cfg.lstm_size,
                dueling=self.cfg.dueling,
            )
            if self.cfg.lazy_head:  # frozen: outside the optimizer, no gradient to keep
                for lazy in (self.online.head, self.online.lstm):
                    if lazy is not None:
                        init_like_torch_0_3(lazy)
                        lazy.requires_grad_(False)
        self._check_bn_train_acting()
        self.online.to(self.device)
        if self.cfg.channels_last:  # the frames from _input already have this layout
            self.online.to(memory_format=torch.channels_last)
        self.target: QNetwork | None = None
        if self.cfg.target_update > 0:
            self.target = copy.deepcopy(self.online)
            self.target.requires_grad_(False)
        # After the whole network exists: the original built its head lazily, in the first
        # forward(), after the optimizer, so the head never trained (lazy_head brings that back).
        opt_cls = {"RMSprop": torch.optim.RMSprop, "Adam": torch.optim.Adam}[self.cfg.optimizer]
        trainable = [p for p in self.online.parameters() if p.requires_grad]
        # foreach: one fused call over all tensors instead of a Python loop (CPU default is off);
        # fused: one kernel per tensor group, the same update rounded differently.
        if self.cfg.fused_optimizer:
            self.optimizer = opt_cls(trainable, lr=self.cfg.lr, fused=True)
        else:
            self.optimizer = opt_cls(trainable, lr=self.cfg.lr, foreach=True)
        self.rng = np.random.Generator(np.random.PCG64(self.seed))
        if self.cfg.prioritized:
            self.replay: ReplayMemory = PrioritizedReplay(
                self.cfg.replay_memory, shape, self.rng, self.cfg.per_alpha, self.cfg.per_eps
            )
        else:
            self.replay = ReplayMemory(self.cfg.replay_memory, shape, self.rng)
        self._late = LateTransitions(self.replay) if self.cfg.late_transitions else None
        self.steps = 0  # non-greedy act() calls over all episodes (drives ε), never reset
        self.updates = 0  # optimizer steps taken
        self._hidden: Hidden | None = None  # the acting LSTM state, carried through an episode
        self._recent: np.ndarray | None = None  # frame_stack > 1: (k, H, W, C), newest last

    def _check_bn_train_acting(self) -> None:
        # Train-mode BatchNorm needs more than one value per channel; at batch 1 that is the
        # last conv map's area.
        conv3 = self.online.trunk.conv3
        if self.cfg.bn_train_acting and self.online.feature_size <= conv3.out_channels:
            h, w, _ = self.obs_shape
            raise ValueError(
                f"AgentConfig.bn_train_acting needs a last conv map larger than 1x1 (frames of at "
                f"least 37x37), got {h}x{w} frames"
            )

    # ---------------------------------------------------------------- acting

    @property
    def epsilon(self) -> float:
        """The ε the next exploring act() uses (0 when random actions are disabled)."""
        if not self.cfg.allow_random:
            return 0.0
        c = self.cfg
        return epsilon_at(self.steps, c.eps_start, c.eps_end, c.eps_decay)

    def _input(self, frames: np.ndarray) -> torch.Tensor:
        """uint8 (..., H, W, C) → float (..., C, H, W) on the device, converted once."""
        x = torch.from_numpy(frames).to(self.device).movedim(-1, -3).float()
        return x.div_(255.0) if self.cfg.scale_input else x

    def reset_hidden(self) -> None:
        """Zero the acting LSTM state and frame stack (greedy evaluation episodes, which store
        no replay)."""
        self._hidden = None
        self._recent = None

    def begin_episode(self, obs: np.ndarray) -> None:
        """Call at every training env reset: zero the acting LSTM state, start a replay episode.

        Greedy evaluation episodes, which store nothing, call reset_hidden() instead.
        """
        self._hidden = None
        self._recent = None
        if self._late is not None:
            self._late.begin_episode(obs)
        else:
            self.replay.add_first(obs)

    def _push_frame(self, obs: np.ndarray) -> np.ndarray:
        """The acting frame stack with ``obs`` as its newest frame, as (H, W, k·C).

        Like the LSTM state, it advances on every act() call: one call per env step, or the
        stacks seen when acting differ from the replay's."""
        if self._recent is None:  # episode start: the first frame fills the stack
            self._recent = np.repeat(np.asarray(obs)[None], self.cfg.frame_stack, axis=0)
        else:
            self._recent = np.concatenate([self._recent[1:], np.asarray(obs)[None]])
        return stack_frames(self._recent)

    def act(self, obs: np.ndarray, greedy: bool = False) -> int:
        """ε-greedy action for ``obs`` (greedy=True: argmax, no exploration, steps unchanged)."""
        if self.cfg.frame_stack > 1:
            obs = self._push_frame(obs)
        explore = False
        if not greedy:
            explore = self.cfg.allow_random and self.rng.random() < self.epsilon
            self.steps += 1
        if explore and (not self.cfg.use_lstm or self.cfg.lstm_greedy_only):
            # lstm_greedy_only: the original skipped the forward pass, and so the state update
            return int(self.rng.integers(self.n_actions))
        # Eval mode: BatchNorm running statistics; batch 1 works. The original acted in train
        # mode, normalising each frame by its own statistics (bn_train_acting).
        if self.online.training != self.cfg.bn_train_acting:
            self.online.train(self.cfg.bn_train_acting)
        obs = np.ascontiguousarray(obs)  # torch.from_numpy rejects negative strides
        if not obs.flags.writeable:  # ...and warns on read-only arrays
            obs = obs.copy()
        # inference_mode: no autograd bookkeeping at all (cheaper than no_grad); the same values.
        with torch.inference_mode():
            q, self._hidden = self.online(self._input(obs[None]), self._hidden)
        if explore:  # LSTM: the state advances on random steps too (the original's did not)
            return int(self.rng.integers(self.n_actions))
        return int(q[0].argmax())

    def observe(
        self,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Store the step's transition (terminated stops bootstrapping; truncated does not)."""
        if self._late is not None:
            self._late.observe(action, reward, next_obs, terminated, truncated)
        else:
            self.replay.add(action, reward, next_obs, terminated, truncated)

    # -------------------------------------------------------------- learning

    def _next_values(
        self, online_next_q: torch.Tensor | None, target_next_q: torch.Tensor
    ) -> torch.Tensor:
        """max_a Q_target(s', a), or Q_target(s', argmax_a Q_online(s', a)) for Double DQN."""
        if self.cfg.double_dqn and online_next_q is not None:
            best = online_next_q.argmax(dim=-1, keepdim=True)
            return target_next_q.gather(-1, best).squeeze(-1)
        return target_next_q.max(dim=-1).values

    @property
    def _sequences(self) -> bool:
        """Train on sequences; the original's LSTM (lstm_greedy_only) saw single transitions."""
        return self.cfg.use_lstm and not self.cfg.lstm_greedy_only

    def _terminated(self, batch: dict[str, np.ndarray]) -> torch.Tensor:
        """The target mask; all False with bootstrap_terminal (the original never masked)."""
        terminated = torch.from_numpy(batch["terminated"]).to(self.device)
        return torch.zeros_like(terminated) if self.cfg.bootstrap_terminal else terminated

    def td_loss(
        self, batch: dict[str, np.ndarray]
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(loss, Q(s, a), target) for a batch from ReplayMemory.sample, or from
        sample_sequences with use_lstm (then Q and target are flattened over the valid steps;
        with lstm_greedy_only a sample batch, each transition from a zero LSTM state).

        Runs the networks in their current mode; learn() sets train mode, where the no-grad
        s' pass also moves the BatchNorm running statistics (s' frames are the same
        distribution as s, so the acting statistics stay representative)."""
        if self._sequences:
            return self._sequence_loss(batch)
        dev = self.device
        action = torch.from_numpy(batch["action"]).to(dev)
        reward = torch.from_numpy(batch["reward"]).to(dev)
        terminated = self._terminated(batch)
        discount = batch.get("discount")  # n-step etc.: γ^m, 0 where terminated
        with self._autocast():
            q, _ = self.online(self._input(batch["obs"]))  # LSTM: hidden None, a zero state
        q_sa = q.float().gather(1, action[:, None]).squeeze(1)  # (B,): no B×B broadcast
        # s' in separate no-grad passes: cheaper than one grad pass over [s; s'], whose backward
        # would cover 2B frames.
        with torch.no_grad():
            next_x = self._input(batch["next_obs"])
            with self._autocast():
                if self.target is None:
                    online_next = None  # Double DQN without a target net is plain DQN
                    target_next = self.online(next_x)[0]
                else:
                    online_next = self.online(next_x)[0] if self.cfg.double_dqn else None
                    target_next = self.target(next_x)[0]
            next_v = self._next_values(online_next, target_next).float()
            if discount is None:
                target = td_target(reward, terminated, next_v, self.cfg.gamma)
            else:
                target = reward + torch.from_numpy(discount).to(dev) * next_v
        if "weight" in batch:  # prioritized replay's importance weights
            weight = torch.from_numpy(batch["weight"]).to(dev)
            per_sample = F.smooth_l1_loss(q_sa, target, reduction="none")
            return (weight * per_sample).mean(), q_sa, target
        return F.smooth_l1_loss(q_sa, target), q_sa, target

    def _sequence_loss(
        self, batch: dict[str, np.ndarray]
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        # One online pass over the L+1 frames: positions 0..L-1 give Q(s_t, a_t), positions
        # 1..L (detached) are the same net's values of s_{t+1} with the same hidden history.
        # With burn_in b, positions 0..b-1 only build the LSTM state, without gradient (their
        # backward is most of the saving), and the loss covers steps b..L-1.
        dev = self.device
        b = self.cfg.burn_in
        frames = self._input(batch["frames"])  # (B, L+1, C, H, W)
        mask = torch.from_numpy(batch["mask"]).to(dev)
        action = torch.from_numpy(batch["action"][:, b:]).to(dev)
        reward = torch.from_numpy(batch["reward"][:, b:]).to(dev)
        terminated = self._terminated(batch)[:, b:]
        keep = torch.cat([mask, mask.new_ones(mask.shape[0], 1)], dim=1).float()
        with self._autocast():
            hidden = None
            if b:
                with torch.no_grad():
                    hidden = self.online.sequence_state(frames[:, :b], keep[:, :b])
            q_all = self.online.sequence_q(frames[:, b:], keep[:, b:], hidden).float()
        q_sa = q_all[:, :-1].gather(2, action[..., None]).squeeze(2)  # (B, L - b)
        with torch.no_grad():
            online_next = q_all[:, 1:].detach()
            if self.target is None:
                next_v = self._next_values(None, online_next)
            else:
                with self._autocast():  # the target net burns in over the same frames
                    target_next = self.target.sequence_q(frames, keep)[:, b + 1 :].float()
                next_v = self._next_values(online_next, target_next)
            target = td_target(reward, terminated, next_v, self.cfg.gamma)
        mask = mask[:, b:]
        weight = mask.float()
        per_step = F.smooth_l1_loss(q_sa, target, reduction="none")
        loss = (per_step * weight).sum() / weight.sum()
        return loss, q_sa[mask], target[mask]

    def _autocast(self) -> contextlib.AbstractContextManager:
        """bfloat16 autocast for forward passes with cfg.bf16; otherwise nothing at all."""
        if not self.cfg.bf16:
            return contextlib.nullcontext()
        return torch.autocast(self.device.type, dtype=torch.bfloat16)

    def _clip_gradients(self) -> None:
        c = self.cfg
        if c.grad_clip == "value":  # the original: clamp every element to ±1
            torch.nn.utils.clip_grad_value_(
                self.online.parameters(), c.grad_clip_value, foreach=True
            )
        elif c.grad_clip == "norm":
            torch.nn.utils.clip_grad_norm_(
                self.online.parameters(), c.grad_clip_value, foreach=True
            )

    def learn(self) -> dict[str, float] | None:
        """One optimisation step on a replay batch; None until learning may start."""
        c = self.cfg
        if self.steps < c.learning_starts or len(self.replay) < c.batch_size:
            return None
        if self._sequences:
            batch = self.replay.sample_sequences(c.batch_size, c.seq_len)
        elif self._uses_components:
            batch = self._component_batch()
        else:
            batch = self.replay.sample(c.batch_size)
        # BatchNorm batch statistics for the update; the target net is evaluated the same way
        # (its running statistics are never used and are overwritten at every sync).
        for net in (self.online, self.target):
            if net is not None and not net.training:
                net.train()
        loss, q_sa, target = self.td_loss(batch)
        if c.prioritized:
            td_error = (target - q_sa.detach()).cpu().numpy()
            self.replay.update_priorities(batch["slots"], td_error)  # type: ignore[attr-defined]
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self._clip_gradients()
        self.optimizer.step()
        self.updates += 1
        if self.target is not None and self.updates % c.target_update == 0:
            self.sync_target()
        return {"loss": loss.item(), "q_mean": q_sa.detach().mean().item()}

    @property
    def _uses_components(self) -> bool:
        c = self.cfg
        return c.frame_stack > 1 or c.n_step > 1 or c.augment_shift > 0 or c.prioritized

    @property
    def per_beta(self) -> float:
        """The importance-weight exponent now: per_beta annealed linearly to 1 over steps."""
        c = self.cfg
        return c.per_beta + (1.0 - c.per_beta) * min(1.0, self.steps / c.per_beta_steps)

    def _component_batch(self) -> dict[str, np.ndarray]:
        """A batch with the optional components: stacked frames and n-step returns from the
        stored slots, drawn uniformly or by priority, then randomly shifted."""
        c = self.cfg
        if c.prioritized:
            replay: PrioritizedReplay = self.replay  # type: ignore[assignment]
            slots, weight = replay.sample_prioritized(c.batch_size, self.per_beta)
        else:
            slots, weight = self.replay._sample_valid(c.batch_size), None
        batch = build_batch(self.replay, slots, c.frame_stack, c.n_step, c.gamma)
        if weight is not None:
            batch["weight"], batch["slots"] = weight, slots
        if c.augment_shift > 0:  # s and s' independently, as DrQ does
            batch["obs"] = random_shift(batch["obs"], c.augment_shift, self.rng)
            batch["next_obs"] = random_shift(batch["next_obs"], c.augment_shift, self.rng)
        return batch

    def sync_target(self) -> None:
        """Hard copy of the online network (weights and BatchNorm buffers) into the target."""
        if self.target is not None:
            self.target.load_state_dict(self.online.state_dict())

    # ------------------------------------------------------------ checkpoints

    def state_dict(self) -> dict[str, Any]:
        """A deep copy of everything that shapes future behaviour, for an exact resume.

        Data only (tensors, Python scalars and strings, and containers of them), so that
        torch.load(weights_only=True) reads it back."""
        state = {
            "cfg": dataclasses.asdict(self.cfg),
            "seed": self.seed,
            "online": self.online.state_dict(),
            "target": None if self.target is None else self.target.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "hidden": self._hidden,
            "recent_frames": None if self._recent is None else torch.from_numpy(self._recent),
            "steps": self.steps,
            "updates": self.updates,
            "rng": self.rng.bit_generator.state,
        }
        state = copy.deepcopy(state)  # tensors are live references otherwise
        state["replay"] = self.replay.state_dict()  # already a copy
        if self._late is not None:
            state["late"] = self._late.state_dict()
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.online.load_state_dict(state["online"])
        if self.target is not None:
            self.target.load_state_dict(state["target"] or state["online"])
        self.optimizer.load_state_dict(state["optimizer"])
        hidden = state["hidden"]
        self._hidden = None if hidden is None else tuple(t.to(self.device).clone() for t in hidden)
        recent = state.get("recent_frames")  # absent in bundles from before frame stacking
        self._recent = None if recent is None else recent.numpy().copy()
        self.steps = int(state["steps"])
        self.updates = int(state["updates"])
        self.rng.bit_generator.state = state["rng"]  # the replay shares this generator
        self.replay.load_state_dict(state["replay"])
        if self._late is not None:
            self._late.load_state_dict(state["late"])

    def save(self, path: str | Path) -> None:
        torch.save(self.state_dict(), Path(path))

    @classmethod
    def load(
        cls,
        path: str | Path,
        obs_space: gym.spaces.Box,
        action_space: gym.spaces.Discrete,
        cfg: AgentConfig | None = None,
        device: str | torch.device = "cpu",
    ) -> DQNAgent:
        """Rebuild an agent from save(); ``cfg`` None uses the saved config."""
        # On the CPU: load_state_dict moves the network state to the device, and the replay
        # stays in host memory rather than passing through the accelerator's.
        state = torch.load(Path(path), map_location="cpu", weights_only=True)
        cfg = cfg or AgentConfig(**state["cfg"])
        agent = cls(obs_space, action_space, cfg, device=device, seed=state["seed"])
        agent.load_state_dict(state)
        return agent
