"""SAC's and TD3's updates with hand-written gradients (agent.backward=manual, the default).

At these sizes (two hidden layers of 64 units, batches of 128) an update spends more time in
the autograd engine and in the optimizers' bookkeeping than in arithmetic. So these updates
run without autograd: each backward below calls the aten kernels that autograd's backward
would call, in the order it would call them, and gives the same numbers bit for bit as the
readable updates in sac.py and td3.py (tests/sac/test_fast.py checks whole updates). From
pixels only the MLPs' gradients are by hand: d loss / d features goes on through the
convolutions by autograd (critic_step).

Shapes: N transitions, k stacked critics, activations as mlp_activations / TwinQ.activations
keep them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch
import torch.nn.functional as F
from torch import nn

from pixelreach.rl import polyak_update
from pixelreach.sac.actor_critic import Draw, SquashedGaussianActor, TwinQ, mlp_activations

if TYPE_CHECKING:  # sac.py and td3.py import this module, so it names only their base
    from pixelreach.sac.base import Batch, OffPolicyAgent

aten = torch.ops.aten


def mlp_backward(
    net: nn.Sequential, layers: list[torch.Tensor], d_out: torch.Tensor
) -> list[torch.Tensor]:
    """Gradients of ``net``'s parameters (in net.parameters() order) given d loss / d output;
    ``layers`` from mlp_activations."""
    linears = [m for m in net if isinstance(m, nn.Linear)]
    grads: list[torch.Tensor] = []
    d = d_out
    for i in reversed(range(len(linears))):
        grads += [d.sum(0), d.t().mm(layers[i])]  # bias, then weight: reversed below
        if i > 0:
            d = aten.threshold_backward(d.mm(linears[i].weight), layers[i], 0)
    return grads[::-1]


def twin_backward(
    critic: TwinQ,
    layers: list[torch.Tensor],
    d_q: torch.Tensor,
    weight_grads: bool = True,
    input_grad: bool = False,
) -> tuple[list[torch.Tensor], torch.Tensor | None]:
    """Backward through the first k critics from d loss / d Q (k, N): the gradients of
    critic.weights then critic.biases (when ``weight_grads``; k must be 2), and d loss / d
    input (N, in), summed over the critics (when ``input_grad``)."""
    pairs = critic.layer_pairs(d_q.shape[0])
    d = d_q.unsqueeze(-1)
    weights: list[torch.Tensor] = []
    biases: list[torch.Tensor] = []
    for i in reversed(range(len(pairs))):
        if weight_grads:
            weights.append(layers[i].transpose(1, 2).bmm(d))
            biases.append(d.sum(1, keepdim=True))
        if i > 0 or input_grad:
            d = d.bmm(pairs[i][0].transpose(1, 2))
            if i > 0:
                d = aten.threshold_backward(d, layers[i], 0)
    return weights[::-1] + biases[::-1], d.sum(0) if input_grad else None


def minimum_backward(
    grad: torch.Tensor, a: torch.Tensor, b: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """torch.min(a, b)'s gradient to each side: to the smaller one, halved on a tie."""
    shared = torch.where(a == b, grad / 2, grad)
    return shared.masked_fill(a > b, 0), shared.masked_fill(a < b, 0)


def squashed_sample_backward(
    actor: SquashedGaussianActor,
    draw: Draw,
    d_action: torch.Tensor,
    d_log_prob: torch.Tensor,
) -> list[torch.Tensor]:
    """The actor's parameter gradients through a reparameterised draw (noise held fixed),
    given d loss / d action (N, A) and d loss / d log_prob (N,)."""
    d_term = d_log_prob.unsqueeze(-1).expand_as(draw.u)  # log_prob sums over the action dims
    # -tanh_log_abs_det(u) = -2 (log 2 - u - softplus(-2u))
    d_inner = -d_term * 2.0
    d_u = aten.softplus_backward(-d_inner, -2.0 * draw.u, 1, 20) * -2.0
    d_u = d_u + -d_inner
    d_u = d_u + aten.tanh_backward(d_action, draw.action)
    # the Gaussian term -0.5 noise^2 - log_std, and u = mean + exp(log_std) noise
    d_log_std = -d_term + d_u * draw.noise * draw.std
    low, high = actor.log_std_min, actor.log_std_max
    inside = (draw.raw_log_std >= low).logical_and_(draw.raw_log_std <= high)
    d_log_std = torch.where(inside, d_log_std, 0.0)
    return mlp_backward(actor.net, draw.layers, torch.cat([d_u, d_log_std], dim=-1))


def adam_step(optimizer: torch.optim.Optimizer, grads: list[torch.Tensor]) -> None:
    """One step of ``optimizer`` (a fused Adam from sac.base.adam) with these gradients for
    its parameters, in order. Once its state exists, the fused kernel is called directly with
    that state: the same arithmetic as optimizer.step(), without the ~0.2 ms of bookkeeping
    around it. The state stays the optimizer's, so its state_dict is unchanged."""
    (group,) = optimizer.param_groups
    params = group["params"]
    state = [optimizer.state.get(p) for p in params]
    if not group.get("fused") or group["amsgrad"] or any(s is None for s in state):
        for p, g in zip(params, grads, strict=True):
            p.grad = g
        optimizer.step()
        for p in params:
            p.grad = None
        return
    steps = [s["step"] for s in state]
    torch._foreach_add_(steps, 1)
    beta1, beta2 = group["betas"]
    torch._fused_adam_(
        params,
        grads,
        [s["exp_avg"] for s in state],
        [s["exp_avg_sq"] for s in state],
        [],
        steps,
        lr=group["lr"],
        beta1=beta1,
        beta2=beta2,
        weight_decay=group["weight_decay"],
        eps=group["eps"],
        amsgrad=False,
        maximize=group["maximize"],
    )


def critic_step(
    agent: OffPolicyAgent, layers: list[torch.Tensor], d_q: torch.Tensor, obs: torch.Tensor
) -> None:
    """The critics' Adam step from d loss / d Q (2, N). From pixels the encoder's gradients
    follow: d loss / d features by hand, then autograd through the convolutions, from the graph
    that ``obs`` (the batch's features) keeps."""
    grads, d_input = twin_backward(agent.critic, layers, d_q, True, agent.pixels is not None)
    if agent.pixels:
        encoder = list(agent.pixels.encoder.parameters())
        with torch.enable_grad():
            grads += torch.autograd.grad(obs, encoder, d_input[:, : agent.obs_dim])
    adam_step(agent.critic_optimizer, grads)


@torch.no_grad()  # every gradient below is written out; autograd only for critic_step's convs
def sac_update(agent: OffPolicyAgent, b: Batch, report: bool) -> dict[str, float]:
    """SACAgent._update by hand: each loss as its forward value, its derivatives after it."""
    c, n = agent.cfg, b["reward"].shape[0]
    alpha = agent.log_alpha.detach().exp()
    target = agent._target(b, alpha)

    # critic_loss = (mse(q1, target) + mse(q2, target)) / 2
    layers = agent.critic.activations(b["obs"], b["action"], 2)
    q = layers[-1].squeeze(-1)
    half = torch.tensor(0.5, device=q.device)
    d_q = torch.stack([aten.mse_loss_backward(half, qi, target, 1) for qi in q])
    critic_step(agent, layers, d_q, b["obs"])

    # actor_loss = mean(alpha log pi(a|s) - min Q(s, a)), a drawn from pi, on the critic just
    # updated
    draw = agent.actor.draw(b["obs"], agent.generator)
    layers = agent.critic.activations(b["obs"], draw.action, 2)
    q_pi = layers[-1].squeeze(-1)
    d_mean = torch.full((n,), 1.0 / n, device=q.device)
    d_q = torch.stack(minimum_backward(-d_mean, q_pi[0], q_pi[1]))
    d_action = twin_backward(agent.critic, layers, d_q, False, True)[1][:, agent.obs_dim :]
    adam_step(
        agent.actor_optimizer,
        squashed_sample_backward(agent.actor, draw, d_action, d_mean * alpha),
    )

    log_prob = draw.log_prob
    if c.autotune:  # alpha_loss's gradient in log alpha: -mean(log pi + target entropy)
        d_log_alpha = (
            torch.full_like(log_prob, -1.0 / n) * (log_prob + agent.target_entropy)
        ).sum()
        adam_step(agent.alpha_optimizer, [d_log_alpha])
    agent._update_critic_targets()
    if not report:
        return {}
    critic_loss = 0.5 * (F.mse_loss(q[0], target) + F.mse_loss(q[1], target))
    actor_loss = (alpha * log_prob - torch.min(q_pi[0], q_pi[1])).mean()
    return agent._figures(critic_loss, q[0], q[1], actor_loss, alpha, log_prob)


@torch.no_grad()
def td3_update(agent: OffPolicyAgent, b: Batch, report: bool) -> dict[str, float]:
    """TD3Agent._update by hand, as sac_update."""
    c, n = agent.cfg, b["reward"].shape[0]
    target = agent._target(b)

    # critic_loss = mse(q1, target) + mse(q2, target)
    layers = agent.critic.activations(b["obs"], b["action"], 2)
    q = layers[-1].squeeze(-1)
    one = torch.tensor(1.0, device=q.device)
    d_q = torch.stack([aten.mse_loss_backward(one, qi, target, 1) for qi in q])
    critic_step(agent, layers, d_q, b["obs"])
    metrics = {}
    if report:
        metrics["loss"] = (F.mse_loss(q[0], target) + F.mse_loss(q[1], target)).item()
        metrics["q_mean"] = 0.5 * (q[0].mean() + q[1].mean()).item()
    if agent.updates % c.policy_delay == 0:
        # actor_loss = -mean Q1(s, pi(s)), on the critic just updated
        actor_layers = mlp_activations(agent.actor.net, b["obs"])
        action = torch.tanh(actor_layers[-1])
        layers = agent.critic.activations(b["obs"], action, 1)
        d_q = torch.full((1, n), -1.0 / n, device=q.device)
        d_action = twin_backward(agent.critic, layers, d_q, False, True)[1][:, agent.obs_dim :]
        d_out = aten.tanh_backward(d_action, action)
        adam_step(agent.actor_optimizer, mlp_backward(agent.actor.net, actor_layers, d_out))
        polyak_update(agent.actor_target, agent.actor, c.tau)
        agent._update_critic_targets()
        if report:
            metrics["actor_loss"] = -layers[-1].squeeze(-1)[0].mean().item()
    return metrics
