"""TD3: twin critics, target policy smoothing, delayed actor and target updates."""

from __future__ import annotations

import copy

import numpy as np
import torch
import torch.nn.functional as F

from pixelreach.agent import register
from pixelreach.rl import adam, descend, polyak_update, td_target
from pixelreach.sac import fast
from pixelreach.sac.actor_critic import DeterministicActor, TwinQ
from pixelreach.sac.base import Batch, OffPolicyAgent
from pixelreach.sac.config import TD3Config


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


@register("td3")
class TD3Agent(OffPolicyAgent):
    """TD3 (Fujimoto et al. 2018) on a float Box observation and a Box(-1, 1) action."""

    divergence_knobs = ("lr", "agent.policy_noise", "agent.exploration_noise")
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
        self.critic_optimizer = adam(self._critic_parameters(), c.lr)

    @property
    def exploration(self) -> float:
        """The std of the acting noise (action units)."""
        return float(self.cfg.exploration_noise)

    def _explore_action(self, obs: torch.Tensor) -> np.ndarray:
        action = self._to_action(self.actor(obs))
        noise = self.rng.normal(0.0, self.cfg.exploration_noise, self.action_shape)
        return np.clip(action + noise, -1.0, 1.0).astype(np.float32)

    def _greedy_action(self, actor: torch.nn.Module, obs: torch.Tensor) -> torch.Tensor:
        return actor(obs)

    def _target(self, b: Batch) -> torch.Tensor:
        """The TD target from the smoothed target policy: r + gamma min Q'(s', pi'(s') + noise)."""
        c = self.cfg
        noise = target_policy_noise(
            b["action"].shape, c.policy_noise, c.noise_clip, self.generator, self.device
        )
        next_action = (self.actor_target(b["next_obs"]) + noise).clamp(-1.0, 1.0)
        next_q = torch.min(*self.critic_target(b["next_obs"], next_action))
        return td_target(b["reward"], b["terminated"], next_q, self._discount(b))

    def _update(self, b: Batch, report: bool) -> dict[str, float]:
        """One update as the paper writes it, differentiated by autograd (agent.backward=
        autograd; fast.td3_update is the same by hand). From pixels the critic's loss trains
        the encoder through b["obs"]; the actor reads the features detached."""
        c, metrics = self.cfg, {}
        with torch.no_grad():
            target = self._target(b)
        q1, q2 = self.critic(b["obs"], b["action"])
        critic_loss = F.mse_loss(q1, target) + F.mse_loss(q2, target)
        descend(self.critic_optimizer, critic_loss)
        if report:
            metrics["loss"] = critic_loss.item()
            metrics["q_mean"] = 0.5 * (q1.mean() + q2.mean()).item()

        if self.updates % c.policy_delay == 0:  # delayed: the critic settles between steps
            obs = b["obs"].detach()
            actor_loss = -self.critic.first(obs, self.actor(obs)).mean()
            descend(self.actor_optimizer, actor_loss)
            polyak_update(self.actor_target, self.actor, c.tau)
            self._update_critic_targets()
            if report:
                metrics["actor_loss"] = actor_loss.item()
        return metrics

    _fast_update = fast.td3_update
