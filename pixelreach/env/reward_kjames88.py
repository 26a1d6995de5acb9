"""``kjames88``: kjames88's port's reward, quadratic in the distance.

+K (``reward_k``) on a win; -``reward_loss`` (K when null) on the ground or at the timeout; a
touch of another link costs WRONG_MIDDLE when the gripper's middle is among the touching
links, WRONG_OTHER otherwise; in between, (2.5 - d^2) / 2.5, less 1 when the distance grew
during the step, less 1 for the step itself (d the distance after the step, metres). The port's
numbers are K = 100 and a loss of 100 (``+student=kjames88_gripper``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pixelreach.env.registry import REWARDS
from pixelreach.env.rewards import RewardMode, Step, loss_of

if TYPE_CHECKING:
    from pixelreach.env.rewards import Reward

MIDDLE = "gripper_middle"
WRONG_MIDDLE = -50.0  # the gripper's middle on the tube: nearly right
WRONG_OTHER = -25.0  # any other wrong link
REACH = 2.5  # m^2: the closeness term is 1 at the tube and 0 at sqrt(2.5) m


@REWARDS.register("kjames88")
class Kjames88Reward(RewardMode):
    """+K, -loss, -50/-25 by the wrong link; (2.5 - d^2)/2.5 - [d grew] - 1 in between."""

    needs_tube = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        if s.outcome == "win":
            return {"win": r.k}
        if s.outcome == "wrong_contact":
            return {"wrong_contact": WRONG_MIDDLE if MIDDLE in s.links else WRONG_OTHER}
        if s.outcome is not None:
            return {s.outcome: -loss_of(r)}
        return {
            "closeness": (REACH - s.distance**2) / REACH,
            "receding": -1.0 if s.distance > s.prev_distance else 0.0,
            "step": -1.0,
        }
