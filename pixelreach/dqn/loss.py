"""The DQN's temporal-difference loss: a Huber loss between Q(s, a) and its bootstrapped target,
over single transitions (optionally n-step and importance-weighted) or, for the LSTM, over
stored sequences with an optional burn-in."""

from __future__ import annotations

import contextlib

import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.dqn.config import DQNConfig
from pixelreach.dqn.network import QNetwork
from pixelreach.rl import td_target
from pixelreach.rl.frames import to_input


class TDLoss:
    """``loss(batch)`` → (loss, Q(s, a), target) for the online net and, if any, its target."""

    def __init__(
        self, online: QNetwork, target: QNetwork | None, cfg: DQNConfig, device: torch.device
    ) -> None:
        self.online, self.target, self.cfg, self.device = online, target, cfg, device
        self.on_sequences = cfg.use_lstm  # the LSTM trains on stored sequences

    def __call__(
        self, batch: dict[str, np.ndarray]
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """For a batch from ReplayMemory.sample, or from sample_sequences when on_sequences (then
        Q and target are flattened over the valid steps).

        Runs the networks in their current mode; learn() sets train mode, where the no-grad
        s' pass also moves the BatchNorm running statistics (s' frames are the same
        distribution as s, so the acting statistics stay representative)."""
        if self.on_sequences:
            return self._sequence_loss(batch)
        return self._transition_loss(batch)

    def input(self, frames: np.ndarray) -> torch.Tensor:
        """uint8 frames from the replay as the networks' float input on the device."""
        return to_input(frames, self.device, scale=True)

    def autocast(self) -> contextlib.AbstractContextManager:
        """bfloat16 autocast for forward passes with cfg.bf16; otherwise nothing at all."""
        if not self.cfg.bf16:
            return contextlib.nullcontext()
        return torch.autocast(self.device.type, dtype=torch.bfloat16)

    def _next_values(
        self, online_next_q: torch.Tensor | None, target_next_q: torch.Tensor
    ) -> torch.Tensor:
        """max_a Q_target(s', a), or Q_target(s', argmax_a Q_online(s', a)) for Double DQN."""
        if self.cfg.double_dqn and online_next_q is not None:
            best = online_next_q.argmax(dim=-1, keepdim=True)
            return target_next_q.gather(-1, best).squeeze(-1)
        return target_next_q.max(dim=-1).values

    def _terminated(self, batch: dict[str, np.ndarray]) -> torch.Tensor:
        """The target mask: True where the target does not bootstrap."""
        return torch.from_numpy(batch["terminated"]).to(self.device)

    def _transition_loss(
        self, batch: dict[str, np.ndarray]
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        dev = self.device
        action = torch.from_numpy(batch["action"]).to(dev)
        reward = torch.from_numpy(batch["reward"]).to(dev)
        terminated = self._terminated(batch)
        discount = batch.get("discount")  # n-step etc.: γ^m, 0 where terminated
        with self.autocast():
            q, _ = self.online(self.input(batch["obs"]))  # LSTM: hidden None, a zero state
        q_sa = q.float().gather(1, action[:, None]).squeeze(1)  # (B,): no B×B broadcast
        # s' in separate no-grad passes: cheaper than one grad pass over [s; s'], whose backward
        # would cover 2B frames.
        with torch.no_grad():
            next_x = self.input(batch["next_obs"])
            with self.autocast():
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
        frames = self.input(batch["frames"])  # (B, L+1, C, H, W)
        mask = torch.from_numpy(batch["mask"]).to(dev)
        action = torch.from_numpy(batch["action"][:, b:]).to(dev)
        reward = torch.from_numpy(batch["reward"][:, b:]).to(dev)
        terminated = self._terminated(batch)[:, b:]
        keep = torch.cat([mask, mask.new_ones(mask.shape[0], 1)], dim=1).float()
        with self.autocast():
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
                with self.autocast():  # the target net burns in over the same frames
                    target_next = self.target.sequence_q(frames, keep)[:, b + 1 :].float()
                next_v = self._next_values(online_next, target_next)
            target = td_target(reward, terminated, next_v, self.cfg.gamma)
        mask = mask[:, b:]
        weight = mask.float()
        per_step = F.smooth_l1_loss(q_sa, target, reduction="none")
        loss = (per_step * weight).sum() / weight.sum()
        return loss, q_sa[mask], target[mask]
