"""``luisfelipewb``: luisfelipewb's port's reward (objective 1), on the sign of the approach.

+K (``reward_k``) on a win; -``reward_loss`` (K when null) on the ground or a wrong contact;
TIMEOUT at the timeout, apart from the loss; in between CLOSER while the low-passed approach
is positive, FARTHER otherwise. The port's numbers are K = 100, a loss of 50 and alpha 0.05 (a
low pass that follows the last step almost alone; ``+student=luisfelipewb_arm``).

The port kept that average in a C++ ``float``. An arm pushed against a joint limit stops, the
average then shrinks 20-fold a step, and in single precision it reaches 0 (FARTHER) within
about 34 steps; in double precision it would stay positive for about 250, longer than an
episode, and pay a stalled arm +1 a step.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pixelreach.env.registry import REWARDS
from pixelreach.env.rewards import RewardMode, Step, loss_of

if TYPE_CHECKING:
    from pixelreach.env.rewards import Reward

CLOSER, FARTHER = 1.0, -2.0
TIMEOUT = -10.0


@REWARDS.register("luisfelipewb")
class LuisfelipewbReward(RewardMode):
    """+K, -loss, -10 at the timeout; +1 approaching, -2 otherwise."""

    needs_tube = True
    float32_average = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        if s.outcome == "win":
            return {"win": r.k}
        if s.outcome == "timeout":
            return {"timeout": TIMEOUT}
        if s.outcome is not None:
            return {s.outcome: -loss_of(r)}
        return {"approach": CLOSER if r.avg_delta > 0 else FARTHER}
