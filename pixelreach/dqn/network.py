"""The original's Q-network (its DQN.py), with the head built eagerly so that it trains."""

from __future__ import annotations

import torch
from torch import nn

from pixelreach.rl.frames import conv_trunk, trunk_features

Hidden = tuple[torch.Tensor, torch.Tensor]


def dueling_q(value: torch.Tensor, advantage: torch.Tensor) -> torch.Tensor:
    """Q = V + A − mean_a(A): V (..., 1), A (..., n_actions). Subtracting the mean makes the
    split identifiable (mean_a Q = V) without changing which action is best."""
    return value + advantage - advantage.mean(dim=-1, keepdim=True)


class QNetwork(nn.Module):
    """Three 5x5/stride-2 conv+BN+ReLU blocks (3→16→32→32, no padding), then a linear head.

    With ``use_lstm`` an LSTMCell sits between the trunk and the head (the original's DRQN).
    With ``dueling`` the head gives advantages and a second linear layer ``value`` gives V.
    Without ``batch_norm`` each block is conv+ReLU: the same Q in train and eval mode.
    Input is float (N, C, H, W); 64x64 flattens to 800 features. Use ``eval()`` to act (BatchNorm
    running statistics, works at batch 1) and ``train()`` to learn.
    """

    def __init__(
        self,
        in_shape: tuple[int, int, int],
        n_actions: int,
        use_lstm: bool = False,
        lstm_size: int = 32,
        dueling: bool = False,
        batch_norm: bool = True,
    ) -> None:
        super().__init__()
        c, h, w = in_shape
        self.in_shape = (int(c), int(h), int(w))
        self.n_actions = int(n_actions)
        self.trunk = conv_trunk(c, batch_norm)
        self.feature_size = trunk_features(self.trunk, self.in_shape)
        # Built here, before any optimizer sees parameters(): the original created these lazily in
        # the first forward(), after the optimizer, so they never trained.
        self.lstm = nn.LSTMCell(self.feature_size, lstm_size) if use_lstm else None
        self.head = nn.Linear(lstm_size if use_lstm else self.feature_size, n_actions)
        self.value = nn.Linear(self.head.in_features, 1) if dueling else None

    def _q(self, z: torch.Tensor) -> torch.Tensor:
        if self.value is None:
            return self.head(z)
        return dueling_q(self.value(z), self.head(z))

    @property
    def use_lstm(self) -> bool:
        return self.lstm is not None

    def forward(
        self, x: torch.Tensor, hidden: Hidden | None = None
    ) -> tuple[torch.Tensor, Hidden | None]:
        """Q-values (N, n_actions) and the new LSTM state (None without LSTM).

        ``hidden`` None means a zero LSTM state.
        """
        features = self.trunk(x)
        if self.lstm is None:
            return self._q(features), None
        h, c = self.lstm(features, hidden)
        return self._q(h), (h, c)

    def sequence_q(
        self, x: torch.Tensor, keep: torch.Tensor, hidden: Hidden | None = None
    ) -> torch.Tensor:
        """Q-values (B, T, n_actions) over sequences x (B, T, C, H, W), from the LSTM state
        ``hidden`` at t = 0 (None: zero).

        ``keep`` (B, T) is 1 where a frame belongs to the sequence and 0 on left padding: the
        LSTM state is zeroed after every padded step, so the first real frame starts from a zero
        state. The trunk runs once over all B·T frames (one BatchNorm batch).
        """
        b, t = x.shape[:2]
        features = self._trunk_frames(x).view(b, t, -1)
        if self.lstm is None:
            return self._q(features)
        outputs, _ = self._unroll(features, keep, hidden)
        return self._q(outputs)

    def sequence_state(self, x: torch.Tensor, keep: torch.Tensor) -> Hidden:
        """The LSTM state after sequences x (B, T, C, H, W) from a zero state, masked by
        ``keep`` as in sequence_q: a burn-in's warm-up, without the head."""
        if self.lstm is None:
            raise ValueError("sequence_state needs the LSTM")
        b, t = x.shape[:2]
        features = self._trunk_frames(x).view(b, t, -1)
        return self._unroll(features, keep, None)[1]

    def trunk_statistics(self, x: torch.Tensor) -> None:
        """Run frames (N, C, H, W) or sequences (B, T, C, H, W) through the trunk alone: in
        train mode, what moves BatchNorm's running statistics and nothing else."""
        if x.dim() == 4:
            self.trunk(x)
        else:
            self._trunk_frames(x)

    def _trunk_frames(self, x: torch.Tensor) -> torch.Tensor:
        # The agent's frames arrive channels_last; a time slice of them (burn-in) flattens into
        # a copy, which must keep that layout or the convolutions take another kernel (other
        # rounding, and slower). A no-op where the flatten is a view.
        frames = x.flatten(0, 1)
        return self.trunk(frames.contiguous(memory_format=torch.channels_last))

    def _unroll(
        self, features: torch.Tensor, keep: torch.Tensor, hidden: Hidden | None
    ) -> tuple[torch.Tensor, Hidden]:
        assert self.lstm is not None
        if hidden is None:
            h = features.new_zeros(features.shape[0], self.lstm.hidden_size)
            c = torch.zeros_like(h)
        else:
            h, c = hidden
        outputs = []
        for step in range(features.shape[1]):
            h, c = self.lstm(features[:, step], (h, c))
            k = keep[:, step, None]
            h, c = h * k, c * k
            outputs.append(h)
        return torch.stack(outputs, dim=1), (h, c)
