"""``guarded``: a reward under which a crash is never cheaper than searching until the timeout.

The report's reward pays -K for touching the ground but charges about beta*epsilon for every
step that does not approach, and -2K at the timeout: on a hard placement, crashing early is
the better return, and on the 2-D field that is what a DQN learns. Here:

* each step costs ``c = K / (2 t_max)``, so searching all episode long costs K/2;
* a potential-based shaping term, ``beta (gamma Phi(s') - Phi(s))`` with
  ``Phi = -min(d, D_CAP)`` (0 in an absorbing state), rewards approach without changing which
  policy is best;
* a win pays ``K (2 - t / t_max)``, as the report's;
* a crash (ground, wrong contact) costs ``P = beta D_CAP + c t_max + K``; a timeout adds nothing.

The guarantee, for every gamma in [0, 1]: from any state, crashing on the next step returns at
least K less than any continuation that runs to the timeout. The shaping of a continuation
telescopes to at least ``beta (d - D_CAP)``, its step costs to at least ``-c t_max``, while the
crash returns ``beta d - c - P``; the difference is at most ``beta D_CAP + c t_max - P = -K``.
With gamma = 1 the same holds for whole episodes from one start state, whatever their paths.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pixelreach.env.registry import REWARDS
from pixelreach.env.rewards import RewardMode, Step, win_reward

if TYPE_CHECKING:
    from pixelreach.env.rewards import Reward

D_CAP = 3.0  # metres: the potential's floor; farther than the arm's whole workspace spans


def step_cost(r: Reward) -> float:
    """c, the cost of one step: K/2 over a whole episode."""
    return r.k / (2.0 * r.max_steps)


def crash_penalty(r: Reward) -> float:
    """P: more than the largest shaping gain plus a whole episode's step costs, by K."""
    return r.beta * D_CAP + step_cost(r) * r.max_steps + r.k


@REWARDS.register("guarded")
class GuardedReward(RewardMode):
    """Shaped approach, a step cost and a crash penalty that dominates any timeout."""

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        phi_next = 0.0 if s.absorbing else -min(s.distance, D_CAP)
        terms = {
            "shaping": r.beta * (r.gamma * phi_next + min(s.prev_distance, D_CAP)),
            "step": -step_cost(r),
        }
        if s.outcome == "win":
            terms["win"] = win_reward(r.k, s.t, r.max_steps)
        elif s.outcome in ("ground", "wrong_contact"):
            terms["crash"] = -crash_penalty(r)
        return terms
