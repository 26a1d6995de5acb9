"""The hand-written updates (sac/backprop.py) against autograd: from the same agent and the same
batches, the losses written plainly and differentiated by autograd give the same parameters,
bit for bit, after every update."""

import pytest
import torch
import torch.nn.functional as F

from pixelreach.rl import polyak_update, td_target
from pixelreach.sac.backprop import minimum_backward
from pixelreach.sac.sac import alpha_loss
from pixelreach.sac.td3 import target_policy_noise

from .common import make_agent, run
from .point_env import PointGoalEnv


def autograd_step(optimizer: torch.optim.Optimizer, loss: torch.Tensor) -> None:
    optimizer.zero_grad(set_to_none=True)
    loss.backward(inputs=[p for group in optimizer.param_groups for p in group["params"]])
    optimizer.step()


def sac_update(agent, b) -> None:
    """SAC's update as the paper writes it, through autograd."""
    c = agent.cfg
    alpha = agent.log_alpha.detach().exp()
    with torch.no_grad():
        next_action, next_log_prob = agent.actor.sample(b["next_obs"], agent.generator)
        next_q = torch.min(*agent.critic_target(b["next_obs"], next_action))
        target = td_target(b["reward"], b["terminated"], next_q - alpha * next_log_prob, c.gamma)
    q1, q2 = agent.critic(b["obs"], b["action"])
    autograd_step(agent.critic_optimizer, 0.5 * (F.mse_loss(q1, target) + F.mse_loss(q2, target)))
    action, log_prob = agent.actor.sample(b["obs"], agent.generator)
    q_pi = torch.min(*agent.critic(b["obs"], action))
    autograd_step(agent.actor_optimizer, (alpha * log_prob - q_pi).mean())
    if c.autotune:
        loss = alpha_loss(agent.log_alpha, log_prob, agent.target_entropy)
        autograd_step(agent.alpha_optimizer, loss)
    polyak_update(agent.critic_target, agent.critic, c.tau)


def td3_update(agent, b) -> None:
    """TD3's update as the paper writes it, through autograd."""
    c = agent.cfg
    with torch.no_grad():
        noise = target_policy_noise(
            b["action"].shape, c.policy_noise, c.noise_clip, agent.generator
        )
        next_action = (agent.actor_target(b["next_obs"]) + noise).clamp(-1.0, 1.0)
        next_q = torch.min(*agent.critic_target(b["next_obs"], next_action))
        target = td_target(b["reward"], b["terminated"], next_q, c.gamma)
    q1, q2 = agent.critic(b["obs"], b["action"])
    autograd_step(agent.critic_optimizer, F.mse_loss(q1, target) + F.mse_loss(q2, target))
    if agent.updates % c.policy_delay == 0:
        actor_loss = -agent.critic.first(b["obs"], agent.actor(b["obs"])).mean()
        autograd_step(agent.actor_optimizer, actor_loss)
        polyak_update(agent.actor_target, agent.actor, c.tau)
        polyak_update(agent.critic_target, agent.critic, c.tau)


def learned_tensors(agent) -> dict[str, torch.Tensor]:
    out = {}
    for name in agent._NETS:
        out |= {f"{name}.{k}": v for k, v in getattr(agent, name).state_dict().items()}
    return out | {name: getattr(agent, name) for name in agent._TENSORS}


# batch 24: a mean's 1/N that is not a power of two; 2 updates per step: the first one's
# figures are skipped
@pytest.mark.parametrize("batch, updates_per_step", [(16, 1), (24, 1), (16, 2)])
@pytest.mark.parametrize("kind, update", [("sac", sac_update), ("td3", td3_update)])
def test_updates_equal_autograds_bit_for_bit(kind, update, batch, updates_per_step):
    env = PointGoalEnv()
    cfg = {"batch_size": batch, "updates_per_step": updates_per_step}
    by_hand, by_autograd = make_agent(kind, env, **cfg), make_agent(kind, env, **cfg)
    run(by_hand, env, 60, learn=False)
    run(by_autograd, env, 60, learn=False)
    for _ in range(8):
        by_hand.learn()
        for _ in range(updates_per_step):
            by_autograd.updates += 1
            update(by_autograd, by_autograd._sample())
        expected = learned_tensors(by_autograd)
        for name, value in learned_tensors(by_hand).items():
            assert torch.equal(value, expected[name]), name


def test_minimum_backward_sends_the_gradient_to_the_smaller_and_halves_ties():
    a = torch.tensor([1.0, 2.0, 3.0], requires_grad=True)
    b = torch.tensor([2.0, 2.0, 1.0], requires_grad=True)
    grad = torch.tensor([1.0, 4.0, 8.0])
    torch.min(a, b).backward(grad)
    da, db = minimum_backward(grad, a.detach(), b.detach())
    assert torch.equal(da, a.grad) and torch.equal(db, b.grad)
    assert da.tolist() == [1.0, 2.0, 0.0] and db.tolist() == [0.0, 2.0, 8.0]
