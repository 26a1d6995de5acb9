"""Soft Actor-Critic: twin critics, a squashed Gaussian policy, learned entropy temperature."""

from __future__ import annotations

import copy
import math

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
from pixelreach.sac.config import SACConfig
from pixelreach.sac.networks import SquashedGaussianActor, TwinQ


def alpha_loss(
    log_alpha: torch.Tensor, log_prob: torch.Tensor, target_entropy: float
) -> torch.Tensor:
    """-log alpha (log pi + target entropy), batch mean: its gradient in log alpha is
    entropy - target, so descent raises alpha while the policy's entropy is below target."""
    return -(log_alpha * (log_prob.detach() + target_entropy)).mean()


class SACAgent(OffPolicyAgent):
    """SAC (Haarnoja et al. 2018) on a float Box observation and a Box(-1, 1) action."""

    algorithm = "sac"
    config_cls = SACConfig
    cfg: SACConfig
    _NETS = ("actor", "critic", "critic_target")
    _OPTIMIZERS = ("actor_optimizer", "critic_optimizer", "alpha_optimizer")
    _TENSORS = ("log_alpha",)

    def _build(self, obs_dim: int, act_dim: int) -> None:
        c, dev = self.cfg, self.device
        self.actor = SquashedGaussianActor(
            obs_dim, act_dim, c.hidden_sizes, c.log_std_min, c.log_std_max
        ).to(dev)
        self.critic = TwinQ(obs_dim, act_dim, c.hidden_sizes).to(dev)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.log_alpha = torch.tensor(math.log(c.alpha_init), device=dev, requires_grad=True)
        self.target_entropy = -float(act_dim) if c.target_entropy is None else c.target_entropy
        self.actor_optimizer = adam(self.actor.parameters(), c.lr)
        self.critic_optimizer = adam(self.critic.parameters(), c.lr)
        self.alpha_optimizer = adam([self.log_alpha], c.lr)

    @property
    def alpha(self) -> float:
        """The entropy temperature (reward units per nat)."""
        return self.log_alpha.exp().item()

    @property
    def exploration(self) -> float:
        """SAC explores by its entropy bonus: the current alpha."""
        return self.alpha

    def _explore_action(self, obs: torch.Tensor) -> np.ndarray:
        return self._to_action(self.actor.sample(obs, self.generator)[0])

    def _greedy_action(self, obs: torch.Tensor) -> torch.Tensor:
        return self.actor.deterministic(obs)

    def _update(self, b: Batch) -> dict[str, float]:
        c = self.cfg
        alpha = self.log_alpha.detach().exp()
        with torch.no_grad():  # the soft value of s' under the current policy
            next_action, next_log_prob = self.actor.sample(b["next_obs"], self.generator)
            next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
            target = td_target(
                b["reward"], b["terminated"], next_q - alpha * next_log_prob, c.gamma
            )
        q1, q2 = self.critic(b["obs"], b["action"])
        critic_loss = 0.5 * (F.mse_loss(q1, target) + F.mse_loss(q2, target))
        optimizer_step(self.critic_optimizer, critic_loss)

        # The critic is fixed while the actor climbs it: optimizer_step computes no gradient
        # for the critic's parameters.
        action, log_prob = self.actor.sample(b["obs"], self.generator)
        q_pi = torch.min(*self.critic(b["obs"], action))
        actor_loss = (alpha * log_prob - q_pi).mean()
        optimizer_step(self.actor_optimizer, actor_loss)

        if c.autotune:
            optimizer_step(
                self.alpha_optimizer, alpha_loss(self.log_alpha, log_prob, self.target_entropy)
            )
        polyak_update(self.critic_target, self.critic, c.tau)
        figures = torch.stack(  # one copy out instead of five .item() calls
            [
                critic_loss.detach(),
                0.5 * (q1.detach().mean() + q2.detach().mean()),
                actor_loss.detach(),
                alpha,
                -log_prob.detach().mean(),
            ]
        ).tolist()
        return dict(zip(("loss", "q_mean", "actor_loss", "alpha", "entropy"), figures, strict=True))
