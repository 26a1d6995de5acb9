"""TD3: twin critics, target policy smoothing, delayed actor and target updates."""

from __future__ import annotations

import copy

import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.dqn.loss import td_target
from pixelreach.sac.base import (
    Batch,
    OffPolicyAgent,
    adam,
    optimizer_step,
    polyak_update,
)
from pixelreach.sac.config import TD3Config
from pixelreach.sac.networks import DeterministicActor, TwinQ


def target_policy_noise(
    shape: tuple[int, ...],
    std: float,
    clip: float,
    generator: torch.Generator,
    device: torch.device | str = "cpu",
) -> torch.Tensor:
    """Gaussian noise N(0, std^2) clipped to [-clip, clip], for the target policy's action."""
    noise = torch.randn(shape, generator=generator, device=device) * std
    return noise.clamp(-clip, clip)


class TD3Agent(OffPolicyAgent):
    """TD3 (Fujimoto et al. 2018) on a float Box observation and a Box(-1, 1) action."""

    algorithm = "td3"
    config_cls = TD3Config
    cfg: TD3Config
    _NETS = ("actor", "actor_target", "critic", "critic_target")
    _OPTIMIZERS = ("actor_optimizer", "critic_optimizer")

    def _build(self, obs_dim: int, act_dim: int) -> None:
        c, dev = self.cfg, self.device
        self.actor = DeterministicActor(obs_dim, act_dim, c.hidden_sizes).to(dev)
        self.actor_target = copy.deepcopy(self.actor).requires_grad_(False)
        self.critic = TwinQ(obs_dim, act_dim, c.hidden_sizes).to(dev)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.actor_optimizer = adam(self.actor.parameters(), c.lr)
        self.critic_optimizer = adam(self.critic.parameters(), c.lr)

    @property
    def exploration(self) -> float:
        """The std of the acting noise (action units)."""
        return float(self.cfg.exploration_noise)

    def _explore_action(self, obs: torch.Tensor) -> np.ndarray:
        action = self._to_action(self.actor(obs))
        noise = self.rng.normal(0.0, self.cfg.exploration_noise, self.action_shape)
        return np.clip(action + noise, -1.0, 1.0).astype(np.float32)

    def _greedy_action(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor(obs)

    def _update(self, b: Batch) -> dict[str, float]:
        c = self.cfg
        with torch.no_grad():  # smoothing: a clipped-noise neighbourhood of the target action
            noise = target_policy_noise(
                b["action"].shape, c.policy_noise, c.noise_clip, self.generator, self.device
            )
            next_action = (self.actor_target(b["next_obs"]) + noise).clamp(-1.0, 1.0)
            next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
            target = td_target(b["reward"], b["terminated"], next_q, c.gamma)
        q1, q2 = self.critic(b["obs"], b["action"])
        critic_loss = F.mse_loss(q1, target) + F.mse_loss(q2, target)
        optimizer_step(self.critic_optimizer, critic_loss)
        metrics = {
            "loss": critic_loss.item(),
            "q_mean": 0.5 * (q1.detach().mean() + q2.detach().mean()).item(),
        }
        if self.updates % c.policy_delay == 0:  # delayed: the critic settles between steps
            # optimizer_step leaves the critic's parameters without gradients
            actor_loss = -self.critic.first(b["obs"], self.actor(b["obs"])).mean()
            optimizer_step(self.actor_optimizer, actor_loss)
            polyak_update(self.actor_target, self.actor, c.tau)
            polyak_update(self.critic_target, self.critic, c.tau)
            metrics["actor_loss"] = actor_loss.item()
        return metrics
