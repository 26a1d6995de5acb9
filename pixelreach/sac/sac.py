"""Soft Actor-Critic: twin critics, a squashed Gaussian policy, learned entropy temperature."""

from __future__ import annotations

import copy
import math

import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.agent import register
from pixelreach.rl import adam, descend, td_target
from pixelreach.sac import fast
from pixelreach.sac.actor_critic import SquashedGaussianActor, TwinQ
from pixelreach.sac.base import Batch, OffPolicyAgent
from pixelreach.sac.config import SACConfig


def alpha_loss(
    log_alpha: torch.Tensor, log_prob: torch.Tensor, target_entropy: float
) -> torch.Tensor:
    """-log alpha (log pi + target entropy), batch mean: its gradient in log alpha is
    entropy - target, so descent raises alpha while the policy's entropy is below target."""
    return -(log_alpha * (log_prob.detach() + target_entropy)).mean()


@register("sac")
class SACAgent(OffPolicyAgent):
    """SAC (Haarnoja et al. 2018) on a float Box observation and a Box(-1, 1) action."""

    divergence_knobs = ("lr", "agent.alpha_init", "agent.log_std_max")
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
        self.critic_optimizer = adam(self._critic_parameters(), c.lr)
        self.alpha_optimizer = adam([self.log_alpha], c.lr if c.alpha_lr is None else c.alpha_lr)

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

    def _greedy_action(self, actor: torch.nn.Module, obs: torch.Tensor) -> torch.Tensor:
        return actor.deterministic(obs)

    def _target(self, b: Batch, alpha: torch.Tensor) -> torch.Tensor:
        """The soft TD target: r + gamma (min Q'(s', a') - alpha log pi(a'|s')), a' ~ pi(s')."""
        next_action, next_log_prob = self.actor.sample(b["next_obs"], self.generator)
        next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
        soft_next = next_q - alpha * next_log_prob
        return td_target(b["reward"], b["terminated"], soft_next, self._discount(b))

    def _update(self, b: Batch, report: bool) -> dict[str, float]:
        """One update as the paper writes it, differentiated by autograd (agent.backward=
        autograd; fast.sac_update is the same by hand). From pixels b["obs"] carries the
        encoder's graph: the critic's loss trains the encoder, the actor's reads it detached."""
        alpha = self.log_alpha.detach().exp()
        with torch.no_grad():
            target = self._target(b, alpha)
        q1, q2 = self.critic(b["obs"], b["action"])
        critic_loss = 0.5 * (F.mse_loss(q1, target) + F.mse_loss(q2, target))
        descend(self.critic_optimizer, critic_loss)

        obs = b["obs"].detach()
        action, log_prob = self.actor.sample(obs, self.generator)
        actor_loss = (alpha * log_prob - torch.min(*self.critic(obs, action))).mean()
        descend(self.actor_optimizer, actor_loss)
        if self.cfg.autotune:
            descend(self.alpha_optimizer, alpha_loss(self.log_alpha, log_prob, self.target_entropy))

        self._update_critic_targets()
        if not report:
            return {}
        return self._figures(critic_loss, q1, q2, actor_loss, alpha, log_prob)

    _fast_update = fast.sac_update

    @torch.no_grad()
    def _figures(self, critic_loss, q1, q2, actor_loss, alpha, log_prob) -> dict[str, float]:
        """What learn() reports, in one copy out instead of five .item() calls."""
        figures = [critic_loss, 0.5 * (q1.mean() + q2.mean()), actor_loss, alpha, -log_prob.mean()]
        keys = ("loss", "q_mean", "actor_loss", "alpha", "entropy")
        return dict(zip(keys, torch.stack(figures).tolist(), strict=True))
