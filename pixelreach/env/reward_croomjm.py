"""``croomjm``: croomjm's port's reward, a reward per touched link.

Its plugin ended an episode on a touch of the gripper base (+50) or of link2 (+5), both
counted as wins of the arm (a touch of any other link went on); the gripper's box on the
ground cost -10 and the timeout -1; in between, the low-passed approach itself, unscaled
(its EMA with alpha 0.3). Here the gripper base's touch pays K (``reward_k``), link2's
LINK2_CONTACT; the ground and any other loss cost ``reward_loss`` (K when null); the timeout
costs TIMEOUT. The ``+student=croomjm_arm`` preset sets the win links and the rest.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pixelreach.env.registry import REWARDS
from pixelreach.env.rewards import RewardMode, Step, loss_of

if TYPE_CHECKING:
    from pixelreach.env.rewards import Reward

GRIPPER_BASE = "gripperbase"  # the udacity arm's COLLISION_GRIPPER link
LINK2_CONTACT = 5.0  # the port's ARM_COLLISION_REWARD (link2, the forearm)
TIMEOUT = -1.0  # the port's TIMEOUT_REWARD, apart from the ground's loss


@REWARDS.register("croomjm")
class CroomjmReward(RewardMode):
    """+K for the gripper base's touch, +5 for another winning link's, -loss on the ground,
    -1 at the timeout, the low-passed approach in between."""

    needs_tube = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        if s.outcome == "win":
            if GRIPPER_BASE in s.links:
                return {"win": r.k}
            return {"win": LINK2_CONTACT}
        if s.outcome == "timeout":
            return {"timeout": TIMEOUT}
        if s.outcome is not None:
            return {s.outcome: -loss_of(r)}
        return {"progress": r.avg_delta}
