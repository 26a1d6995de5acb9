"""MLP actors (squashed Gaussian for SAC, deterministic tanh for TD3) and twin Q critics.

All networks take flat float observations (N, obs_dim) and act in [-1, 1]^act_dim.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import torch
import torch.nn.functional as F
from torch import nn

from pixelreach.rl import mlp

_LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)


def mlp_activations(net: nn.Sequential, x: torch.Tensor) -> list[torch.Tensor]:
    """``net(x)`` by the same ops, keeping the input and every layer's output: [x, relu(z1),
    ..., z_out]; sac/fast.py differentiates through them."""
    layers = [x]
    for module in net:
        if isinstance(module, nn.Linear):
            layers.append(F.linear(layers[-1], module.weight, module.bias))
        else:
            layers[-1] = torch.relu(layers[-1])
    return layers


class Draw(NamedTuple):
    """One reparameterised draw of SquashedGaussianActor, with its intermediate values."""

    layers: list[torch.Tensor]  # mlp_activations of the actor's net
    raw_log_std: torch.Tensor  # the net's log std before the clamp
    noise: torch.Tensor  # the standard normal draw
    std: torch.Tensor
    u: torch.Tensor  # mean + std * noise, before tanh
    action: torch.Tensor  # tanh(u)
    log_prob: torch.Tensor  # (N,) nats


def tanh_log_abs_det(u: torch.Tensor) -> torch.Tensor:
    """log |d tanh(u) / du| = log(1 - tanh(u)^2), elementwise, without cancellation.

    1 - tanh(u)^2 = 4 / (e^u + e^-u)^2, whose log is 2 (log 2 - u - softplus(-2u)); the naive
    form rounds to log(0) once |u| passes about 9 in float32.
    """
    return 2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))


def squashed_gaussian_log_prob(
    u: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor
) -> torch.Tensor:
    """log density of a = tanh(u) for u ~ N(mean, exp(log_std)^2) diagonal, summed over the
    last dim: the change of variables subtracts log |det da/du| from the Gaussian's."""
    z = (u - mean) * torch.exp(-log_std)
    gaussian = -0.5 * z.pow(2) - log_std - _LOG_SQRT_2PI
    return (gaussian - tanh_log_abs_det(u)).sum(dim=-1)


class SquashedGaussianActor(nn.Module):
    """SAC's policy: an MLP gives the mean and the clamped log std of a Gaussian in u-space;
    actions are tanh(u)."""

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden: Sequence[int],
        log_std_min: float = -20.0,
        log_std_max: float = 2.0,
    ) -> None:
        super().__init__()
        self.net = mlp(obs_dim, hidden, 2 * act_dim)
        self.log_std_min, self.log_std_max = float(log_std_min), float(log_std_max)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, log_std), each (N, act_dim), of the pre-tanh Gaussian."""
        mean, log_std = self.net(obs).chunk(2, dim=-1)
        return mean, log_std.clamp(self.log_std_min, self.log_std_max)

    def sample(
        self, obs: torch.Tensor, generator: torch.Generator | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """A reparameterised action (N, act_dim) and its log density (N,) (nats)."""
        draw = self.draw(obs, generator)
        return draw.action, draw.log_prob

    def draw(self, obs: torch.Tensor, generator: torch.Generator | None = None) -> Draw:
        """sample(), keeping what its backward pass needs (sac/fast.py)."""
        layers = mlp_activations(self.net, obs)
        mean, raw_log_std = layers[-1].chunk(2, dim=-1)
        log_std = raw_log_std.clamp(self.log_std_min, self.log_std_max)
        noise = torch.randn(mean.shape, generator=generator, device=mean.device, dtype=mean.dtype)
        std = log_std.exp()
        u = mean + std * noise
        # squashed_gaussian_log_prob with its standardised z = (u - mean) / std known: the noise
        gaussian = -0.5 * noise.square() - log_std - _LOG_SQRT_2PI
        action = torch.tanh(u)
        log_prob = (gaussian - tanh_log_abs_det(u)).sum(dim=-1)
        return Draw(layers, raw_log_std, noise, std, u, action, log_prob)

    def deterministic(self, obs: torch.Tensor) -> torch.Tensor:
        """tanh of the mean: the evaluation action."""
        return torch.tanh(self(obs)[0])


class DeterministicActor(nn.Module):
    """TD3's policy: an MLP followed by tanh."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int]) -> None:
        super().__init__()
        self.net = mlp(obs_dim, hidden, act_dim)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.net(obs))


class TwinQ(nn.Module):
    """Two independent Q(s, a) MLPs on the concatenated observation and action, evaluated in one
    batched forward: layer i of both critics is one (2, in, out) weight and a (2, 1, out) bias,
    so each layer is one baddbmm instead of two linears (half the small ops, forward and
    backward). Initialised exactly as two nn.Linear MLPs built q1 first, then q2."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int]) -> None:
        super().__init__()
        twins = [mlp(obs_dim + act_dim, hidden, 1) for _ in range(2)]
        layers = [[m for m in net if isinstance(m, nn.Linear)] for net in twins]
        self.weights = nn.ParameterList(
            nn.Parameter(torch.stack([a.weight.detach().T, b.weight.detach().T]))
            for a, b in zip(*layers, strict=True)
        )
        self.biases = nn.ParameterList(
            nn.Parameter(torch.stack([a.bias.detach(), b.bias.detach()]).unsqueeze(1))
            for a, b in zip(*layers, strict=True)
        )
        # (weight, bias) per layer, as plain attributes: indexing a ParameterList costs ~10 us
        self.pairs = tuple(zip(self.weights, self.biases, strict=True))

    @property
    def widths(self) -> list[int]:
        """Output width of each layer (units), the last one 1."""
        return [int(w.shape[-1]) for w in self.weights]

    def layer_pairs(self, k: int) -> tuple[tuple[torch.Tensor, torch.Tensor], ...]:
        """(weight, bias) per layer of the first ``k`` critics (no slicing for both: each slice
        is one more op per layer)."""
        if k == len(self.pairs[0][0]):
            return self.pairs
        return tuple((w[:k], b[:k]) for w, b in self.pairs)

    def activations(self, obs: torch.Tensor, action: torch.Tensor, k: int) -> list[torch.Tensor]:
        """The first ``k`` critics' layers: [input (k, N, in), relu(z1), ..., Q (k, N, 1)]."""
        x = torch.cat([obs, action], dim=-1)
        layers = [x.unsqueeze(0).expand(k, *x.shape)]
        last = len(self.pairs) - 1
        for i, (w, b) in enumerate(self.layer_pairs(k)):
            h = torch.baddbmm(b, layers[-1], w)
            layers.append(torch.relu(h) if i < last else h)
        return layers

    def _stacked(self, obs: torch.Tensor, action: torch.Tensor, k: int) -> torch.Tensor:
        """The first ``k`` critics' Q values, (k, N)."""
        return self.activations(obs, action, k)[-1].squeeze(-1)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(Q1, Q2), each (N,)."""
        q = self._stacked(obs, action, 2)
        return q[0], q[1]

    def first(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Q1 alone (N,): TD3's actor ascends only the first critic."""
        return self._stacked(obs, action, 1)[0]
