"""The exploration schedule of the original (DQN.py select_action)."""

from __future__ import annotations

import math


def epsilon_at(steps: float, start: float, end: float, decay: float) -> float:
    """ε after ``steps`` agent steps: end + (start - end) · exp(-steps / decay).

    0.9 / 0.05 / 200 give ≈0.363 at 200, ≈0.120 at 500 and ≈0.0557 at 1000 steps.
    """
    return end + (start - end) * math.exp(-steps / decay)
