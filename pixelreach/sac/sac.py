"""Soft Actor-Critic: twin critics, a squashed Gaussian policy, learned entropy temperature."""

from __future__ import annotations

import copy
import math

import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.agent import register
from pixelreach.rl import adam, descend, td_target
from pixelreach.sac.backprop import (
    adam_step,
    aten,
    minimum_backward,
    squashed_sample_backward,
    twin_backward,
)
from pixelreach.sac.base import Batch, OffPolicyAgent
from pixelreach.sac.config import SACConfig
from pixelreach.sac.networks import SquashedGaussianActor, TwinQ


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

    def _update(self, b: Batch, report: bool) -> dict[str, float]:
        if self.cfg.backward == "autograd":
            return self._update_autograd(b, report)
        # Gradients by hand (sac/backprop.py): the losses are written as their forward values;
        # their derivatives follow each one.
        c, n = self.cfg, b["reward"].shape[0]
        alpha = self.log_alpha.detach().exp()
        # the soft value of s' under the current policy
        next_action, next_log_prob = self.actor.sample(b["next_obs"], self.generator)
        next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
        soft_next = next_q - alpha * next_log_prob
        target = td_target(b["reward"], b["terminated"], soft_next, self._discount(b))

        # critic_loss = (mse(q1, target) + mse(q2, target)) / 2
        layers = self.critic.activations(b["obs"], b["action"], 2)
        q = layers[-1].squeeze(-1)
        half = torch.tensor(0.5, device=q.device)
        d_q = torch.stack([aten.mse_loss_backward(half, qi, target, 1) for qi in q])
        self._critic_step(layers, d_q, b["obs"])

        # actor_loss = mean(alpha log pi(a|s) - min Q(s, a)), a drawn from pi, on the critic
        # just updated
        draw = self.actor.draw(b["obs"], self.generator)
        layers = self.critic.activations(b["obs"], draw.action, 2)
        q_pi = layers[-1].squeeze(-1)
        d_mean = torch.full((n,), 1.0 / n, device=q.device)
        d_q = torch.stack(minimum_backward(-d_mean, q_pi[0], q_pi[1]))
        d_action = twin_backward(self.critic, layers, d_q, False, True)[1][:, self.obs_dim :]
        adam_step(
            self.actor_optimizer,
            squashed_sample_backward(self.actor, draw, d_action, d_mean * alpha),
        )

        log_prob = draw.log_prob
        if c.autotune:  # alpha_loss's gradient in log alpha: -mean(log pi + target entropy)
            d_log_alpha = (
                torch.full_like(log_prob, -1.0 / n) * (log_prob + self.target_entropy)
            ).sum()
            adam_step(self.alpha_optimizer, [d_log_alpha])
        self._update_critic_targets()
        if not report:
            return {}
        critic_loss = 0.5 * (F.mse_loss(q[0], target) + F.mse_loss(q[1], target))
        actor_loss = (alpha * log_prob - torch.min(q_pi[0], q_pi[1])).mean()
        figures = torch.stack(  # one copy out instead of five .item() calls
            [
                critic_loss,
                0.5 * (q[0].mean() + q[1].mean()),
                actor_loss,
                alpha,
                -log_prob.mean(),
            ]
        ).tolist()
        return dict(zip(("loss", "q_mean", "actor_loss", "alpha", "entropy"), figures, strict=True))

    def _update_autograd(self, b: Batch, report: bool) -> dict[str, float]:
        """The same update as the paper writes it, differentiated by autograd: the readable
        reference of _update (equal to it bit for bit, tests/sac/test_backprop.py), and the
        update from pixels, where b["obs"] carries the encoder's graph: the critic's loss
        trains the encoder, the actor's and alpha's read the features detached."""
        c = self.cfg
        alpha = self.log_alpha.detach().exp()
        next_action, next_log_prob = self.actor.sample(b["next_obs"], self.generator)
        next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
        soft_next = next_q - alpha * next_log_prob
        target = td_target(b["reward"], b["terminated"], soft_next, self._discount(b))
        with torch.enable_grad():
            q1, q2 = self.critic(b["obs"], b["action"])
            critic_loss = 0.5 * (F.mse_loss(q1, target) + F.mse_loss(q2, target))
            descend(self.critic_optimizer, critic_loss)
            obs = b["obs"].detach()
            action, log_prob = self.actor.sample(obs, self.generator)
            q_pi = torch.min(*self.critic(obs, action))
            actor_loss = (alpha * log_prob - q_pi).mean()
            descend(self.actor_optimizer, actor_loss)
            if c.autotune:
                descend(
                    self.alpha_optimizer, alpha_loss(self.log_alpha, log_prob, self.target_entropy)
                )
        self._update_critic_targets()
        if not report:
            return {}
        figures = torch.stack(
            [critic_loss, 0.5 * (q1.mean() + q2.mean()), actor_loss, alpha, -log_prob.mean()]
        ).tolist()
        return dict(zip(("loss", "q_mean", "actor_loss", "alpha", "entropy"), figures, strict=True))
