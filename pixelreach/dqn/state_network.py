"""The Q-network for a state observation: an MLP in place of the conv trunk, the same head.

It separates seeing from acting: the same agent, replay and loss as on pixels, reading the
joint angles, velocities and target instead of a frame. Its forward has QNetwork's signature
(no LSTM, so the hidden state is always None)."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from pixelreach.dqn.network import Hidden, dueling_q
from pixelreach.rl import mlp


class StateQNetwork(nn.Module):
    """ReLU layers of widths ``hidden`` over float (N, obs_dim) states, then the linear head
    (and with ``dueling`` a value layer beside it, as QNetwork's)."""

    lstm = None  # no recurrent core: the state carries the velocities a frame lacks

    def __init__(
        self, obs_dim: int, n_actions: int, hidden: Sequence[int], dueling: bool = False
    ) -> None:
        super().__init__()
        self.in_shape = (int(obs_dim),)
        self.n_actions = int(n_actions)
        *layers, last = hidden
        self.trunk = nn.Sequential(*mlp(obs_dim, layers, last), nn.ReLU())
        self.feature_size = int(last)
        self.head = nn.Linear(last, n_actions)
        self.value = nn.Linear(last, 1) if dueling else None

    @property
    def use_lstm(self) -> bool:
        return False

    def forward(
        self, x: torch.Tensor, hidden: Hidden | None = None
    ) -> tuple[torch.Tensor, Hidden | None]:
        """Q-values (N, n_actions) and None (QNetwork's signature; no LSTM state)."""
        z = self.trunk(x)
        if self.value is None:
            return self.head(z), None
        return dueling_q(self.value(z), self.head(z)), None
