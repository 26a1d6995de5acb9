"""The original agent's init and transition bookkeeping, for agent=dqn_original's switches."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import torch
from torch import nn

from pixelreach.rl.replay import ReplayMemory


def init_like_torch_0_3(module: nn.Module) -> None:
    """Re-draw every Linear and LSTMCell in ``module`` as PyTorch 0.3's reset_parameters did:
    weights and biases U(±1/sqrt(in_features)) for Linear, U(±1/sqrt(hidden_size)) for LSTMCell.

    Today's defaults draw from the same ranges; doing it explicitly keeps lazy_head's frozen
    layers the original's whatever later PyTorch versions change.
    """
    for layer in module.modules():
        if isinstance(layer, nn.Linear):
            bound = 1.0 / math.sqrt(layer.in_features)
        elif isinstance(layer, nn.LSTMCell):
            bound = 1.0 / math.sqrt(layer.hidden_size)
        else:
            continue
        with torch.no_grad():
            for p in layer.parameters(recurse=False):
                p.uniform_(-bound, bound)


class LateTransitions:
    """Feeds ReplayMemory the tuples the original stored (late_transitions), through the same
    add_first/add calls as the replay's own.

    Notation: a_t is chosen from frame s_t, r_t is its reward, s_1 the reset frame. The original
    kept the previous and current frame and the action just chosen, and each reward stored
    (s_{t-1}, a_t, s_t, r_t): the action taken *from* s' labels the move that led to s'. It
    started storing only at an episode's 3rd step (it waited for two frame differences), and
    a collision's reward came as a separate message that stored the last tuple once more.

    The tuples still chain frame to frame (s_{t-1} → s_t), so ReplayMemory keeps each frame once,
    its episode starting at s_2. The terminal duplicate is a second transition out of s_{t-1},
    so it goes in as a one-transition episode of its own (two frame copies). The env gives a
    terminated step one reward, so both copies carry it; only the duplicate is marked
    terminated (the ordinary tuple stood for a step that ended nothing).
    """

    def __init__(self, replay: ReplayMemory) -> None:
        self.replay = replay
        self.prev: np.ndarray | None = None  # s_{t-1}
        self.curr: np.ndarray | None = None  # s_t, the frame the step's action was chosen from
        self.t = 0  # steps observed in this episode

    def add_first(self, obs: np.ndarray) -> None:
        self.prev, self.curr, self.t = None, np.array(obs), 0

    def add(
        self,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        if self.curr is None:
            raise RuntimeError("add() before add_first() of this episode")
        self.t += 1
        if self.t >= 3:
            if self.t == 3:
                self.replay.add_first(self.prev)
            # An episode end closes the replay episode without masking the ordinary tuple.
            end = terminated or truncated
            self.replay.add(action, reward, self.curr, terminated=False, truncated=end)
            if terminated:
                self.replay.add_first(self.prev)
                self.replay.add(action, reward, self.curr, terminated=True, truncated=False)
        self.prev, self.curr = self.curr, np.array(next_obs)
        if terminated or truncated:
            self.prev = self.curr = None

    def state_dict(self) -> dict[str, Any]:
        def tensor(frame: np.ndarray | None) -> torch.Tensor | None:
            return None if frame is None else torch.from_numpy(frame.copy())

        return {"prev": tensor(self.prev), "curr": tensor(self.curr), "t": self.t}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        def array(frame: torch.Tensor | None) -> np.ndarray | None:
            return None if frame is None else frame.cpu().numpy().copy()

        self.prev, self.curr, self.t = array(state["prev"]), array(state["curr"]), int(state["t"])
