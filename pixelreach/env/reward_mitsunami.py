"""``mitsunami``: mitsunami's port's reward, with terms in the gripper's and the tube's x.

With WIN = K (``reward_k``) and LOSS = -``reward_loss`` (-K when null), and dx the gripper
box's lowest x less the tube box's (metres; > 0 once the gripper has passed the tube's near
side):

* a win pays 100 WIN; a touch of another link LOSS / 5;
* the gripper on the ground 10 LOSS + 500 dx (a crash beyond the tube costs less);
* the timeout 10 LOSS;
* in between, while the low-passed approach exceeds 0.01 m per step,
  WIN (1 - tanh d) - 100 dx (d the distance after the step); otherwise LOSS - 10 d.

The port's numbers are K = 100, LOSS = -100, alpha 0.9 and a ground threshold of 0.01 m
(``+student=mitsunami_gripper``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from pixelreach.env.registry import REWARDS
from pixelreach.env.rewards import RewardMode, Step, loss_of

if TYPE_CHECKING:
    from pixelreach.env.rewards import Reward

APPROACHING = 0.01  # m per step of low-passed approach above which the approach is rewarded


@REWARDS.register("mitsunami")
class MitsunamiReward(RewardMode):
    """100 WIN, LOSS / 5, 10 LOSS + 500 dx, 10 LOSS; WIN (1 - tanh d) - 100 dx or LOSS - 10 d."""

    needs_tube = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        win, loss = r.k, -loss_of(r)
        dx = s.probe_min_x - s.tube_min_x
        if s.outcome == "win":
            return {"win": 100.0 * win}
        if s.outcome == "wrong_contact":
            return {"wrong_contact": loss / 5.0}
        if s.outcome == "ground":
            return {"ground": 10.0 * loss, "x_offset": 500.0 * dx}
        if s.outcome == "timeout":
            return {"timeout": 10.0 * loss}
        if r.avg_delta > APPROACHING:
            return {"closeness": win * (1.0 - math.tanh(s.distance)), "x_offset": -100.0 * dx}
        return {"idle": loss, "distance": -10.0 * s.distance}
