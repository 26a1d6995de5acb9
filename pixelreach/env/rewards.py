"""Reward functions: distances and outcomes in, a number and its terms out.

``report`` is the report's (its section 3.a); ``linear`` is the project template's, which the
other student ports of the project tuned (constant win and loss, an interim reward linear in the
low-passed approach); the other four are the course page's, for the tube (``Reward``) and for
the point-reach task (``PointReward``). Every mode returns its terms as a dict that sums to the
reward, so a test can recompute it; ``action_penalty`` is an optional extra term for every task
and mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

REWARDS = ("report", "linear", "sparse", "shaped", "misshaped", "potential")
POINT_REWARDS = ("sparse", "shaped", "misshaped", "potential")  # report is the tube's
OUTCOMES = ("win", "wrong_contact", "ground", "timeout")

# Table 1 of the report: the continuous reward's parameters per objective.
TABLE1 = {
    "arm": {"alpha": 0.8, "epsilon": 0.2, "alpha1": -4.0, "beta": 1.0},
    "gripper": {"alpha": 0.6, "epsilon": 0.2, "alpha1": -4.0, "beta": 4.0},
}


def win_reward(k: float, t: int, t_max: int) -> float:
    """K (1 + (1 - t / t_max)): a faster win is worth more, up to 2K."""
    return k * (1.0 + (1.0 - t / t_max))


def low_pass(avg: float, delta: float, alpha: float) -> float:
    """<d>_t = alpha <d>_{t-1} + (1 - alpha) d_t: the report's code (its eq. 1 prints alpha - 1)."""
    return alpha * avg + (1.0 - alpha) * delta


def action_penalty(coefficient: float, effort: float) -> float:
    """-c ||a||^2, the energy cost of one step (``effort`` = ||a||^2 in action fractions)."""
    return -coefficient * effort


def exponential_reward(avg_delta: float, alpha1: float, beta: float, epsilon: float) -> float:
    """beta (1 - exp(alpha1 <d>) - epsilon): grows with approach speed, saturates at beta(1-eps),
    and is -beta*epsilon when standing still, so idling is never a local optimum."""
    return beta * (1.0 - math.exp(alpha1 * avg_delta) - epsilon)


@dataclass
class Reward:
    """One episode's reward bookkeeping (the low-pass state and the previous distance)."""

    mode: str = "report"
    k: float = 10.0  # REWARD_WIN; losses are -K (ground, wrong contact) and -2K (timeout)
    alpha: float = 0.8  # low-pass coefficient of the distance change, in [0, 1]
    epsilon: float = 0.2  # offset that makes standing still cost, in [0, 1]
    alpha1: float = -4.0  # slope of the exponential, per metre (negative)
    beta: float = 1.0  # scale of the continuous reward
    max_steps: int = 100  # t_max of the win reward, agent steps
    gamma: float = 0.9  # discount of the potential-based shaping term
    misshape_gain: float = 6.0  # the lesson's approach-speed multiplier
    loss: float | None = None  # linear: every loss is -loss (None: -k)
    scale: float = 1.0  # linear: interim reward per metre of low-passed approach per step
    offset: float = 0.0  # linear: added to every interim reward (a per-step cost when < 0)

    def __post_init__(self):
        if self.mode not in REWARDS:
            raise ValueError(f"reward must be one of {REWARDS}, got {self.mode!r}")
        checks = {
            "k": self.k > 0,
            "alpha": 0.0 <= self.alpha <= 1.0,
            "epsilon": 0.0 <= self.epsilon <= 1.0,
            "alpha1": self.alpha1 < 0,
            "beta": self.beta > 0,
            "max_steps": self.max_steps >= 1,
            "gamma": 0.0 <= self.gamma <= 1.0,
        }
        for name, ok in checks.items():
            if not ok:
                raise ValueError(f"reward {name}={getattr(self, name)!r} is out of range")
        self.reset(0.0)

    def reset(self, distance: float) -> None:
        self.prev_distance = distance
        self.avg_delta = 0.0

    def __call__(self, outcome: str | None, distance: float, t: int) -> tuple[float, dict]:
        """Reward of step ``t`` (1-based, the winning step included) that ended ``distance``
        metres from the tube with ``outcome`` (None while the episode goes on)."""
        delta = self.prev_distance - distance  # > 0 when approaching
        self.avg_delta = low_pass(self.avg_delta, delta, self.alpha)
        prev, self.prev_distance = self.prev_distance, distance
        win = 1.0 if outcome == "win" else 0.0
        if self.mode == "report":
            terms = self._report_terms(outcome, t)
        elif self.mode == "linear":
            terms = self._linear_terms(outcome)
        elif self.mode == "sparse":
            terms = {"win": win}
        elif self.mode == "shaped":
            terms = {"distance": -distance}
        elif self.mode == "misshaped":
            terms = {"approach_speed": self.misshape_gain * (prev - distance)}
        else:  # potential: Phi = -distance, and an absorbing state's potential is 0
            phi_next = 0.0 if outcome in ("win", "wrong_contact", "ground") else -distance
            terms = {"win": win, "shaping": self.gamma * phi_next - (-prev)}
        return float(sum(terms.values())), terms

    def _linear_terms(self, outcome: str | None) -> dict:
        """The template's: +k on a win, -loss on any loss (timeout included), otherwise
        scale <d> + offset."""
        if outcome == "win":
            return {"win": self.k}
        if outcome is not None:
            return {outcome: -(self.k if self.loss is None else self.loss)}
        return {"progress": self.scale * self.avg_delta + self.offset}

    def _report_terms(self, outcome: str | None, t: int) -> dict:
        if outcome == "win":
            return {"win": win_reward(self.k, t, self.max_steps)}
        if outcome in ("ground", "wrong_contact"):
            return {"loss": -self.k}
        if outcome == "timeout":
            return {"timeout": -2.0 * self.k}
        return {
            "progress": exponential_reward(self.avg_delta, self.alpha1, self.beta, self.epsilon)
        }


@dataclass
class PointReward:
    """The lesson's four rewards for reaching a point, with the previous distance as state.

    sparse: 1 on the steps that end within the tolerance ("win"); shaped: -d; misshaped:
    6 (d_{t-1} - d_t); potential: sparse + gamma Phi(s') - Phi(s) with Phi = -d and Phi = 0 in an
    absorbing (terminal) state.
    """

    mode: str = "sparse"
    gamma: float = 0.9  # discount of the potential-based shaping term
    misshape_gain: float = 6.0  # the lesson's approach-speed multiplier

    def __post_init__(self):
        if self.mode not in POINT_REWARDS:
            raise ValueError(f"point reward must be one of {POINT_REWARDS}, got {self.mode!r}")
        self.reset(0.0)

    def reset(self, distance: float) -> None:
        self.prev_distance = distance

    def __call__(self, outcome: str | None, distance: float, absorbing: bool) -> tuple[float, dict]:
        """Reward of a step that ended ``distance`` metres from the goal with ``outcome``;
        ``absorbing`` when that outcome ends the episode (terminated, not truncated)."""
        prev, self.prev_distance = self.prev_distance, distance
        win = 1.0 if outcome == "win" else 0.0
        if self.mode == "sparse":
            terms = {"win": win}
        elif self.mode == "shaped":
            terms = {"distance": -distance}
        elif self.mode == "misshaped":
            terms = {"approach_speed": self.misshape_gain * (prev - distance)}
        else:
            phi_next = 0.0 if absorbing else -distance
            terms = {"win": win, "shaping": self.gamma * phi_next - (-prev)}
        return float(sum(terms.values())), terms
