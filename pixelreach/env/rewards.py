"""Reward functions: distances and outcomes in, a number and its terms out.

``report`` is the report's (its section 3.a); ``linear`` is the project template's, which the
other student ports of the project tuned (constant win and loss, an interim reward linear in the
low-passed approach); the other four are the course page's, for the tube and the point alike.
A mode is one RewardMode subclass, registered by name (``@REWARDS.register``): it turns a Step
into terms, a dict that sums to the reward, so a test can recompute it. ``Reward`` holds the
parameters and the per-episode state every mode reads. ``action_penalty`` is an optional extra
term for every task and mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pixelreach.env.registry import REWARDS

OUTCOMES = ("win", "wrong_contact", "ground", "timeout")
TERMINAL = frozenset({"win", "wrong_contact", "ground"})  # outcomes that end an episode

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


@dataclass(frozen=True)
class Step:
    """What a reward mode sees of one agent step."""

    outcome: str | None  # win | wrong_contact | ground | timeout, None while it goes on
    distance: float  # metres to the target after the step
    prev_distance: float  # ... and before it
    t: int  # the step's number in the episode, 1-based
    absorbing: bool  # the outcome ends the episode in a terminal state (not a truncation)
    # The tube's tasks also pass what the other ports' rewards read (env/reward_<port>.py):
    links: frozenset[str] = frozenset()  # arm links touching the tube after the step
    probe_min_x: float = math.nan  # the probe's box (udacity: gripper_middle's), its lowest x, m
    tube_min_x: float = math.nan  # the tube's box, its lowest x, metres


class RewardMode:
    """One reward mode: ``terms(r, step)`` reads the parameters and low-pass state of ``r``, a
    Reward. ``needs_tube``: defined only for tasks with the tube (its contacts and losses).
    ``float32_average``: the low-passed approach kept in single precision, as a port that
    tests its sign kept it (a C++ ``float``)."""

    needs_tube: ClassVar[bool] = False
    float32_average: ClassVar[bool] = False

    @classmethod
    def suits(cls, task) -> bool:
        """Whether the mode is defined for ``task`` (a Task class)."""
        return task.uses_tube or not cls.needs_tube

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        raise NotImplementedError


@REWARDS.register("report")
class ReportReward(RewardMode):
    """The report's: a win worth K (1 + (1 - t / t_max)), -K for a ground or wrong contact,
    -2K for a timeout, and the exponential of the low-passed approach in between."""

    needs_tube = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        if s.outcome == "win":
            return {"win": win_reward(r.k, s.t, r.max_steps)}
        if s.outcome in ("ground", "wrong_contact"):
            return {"loss": -r.k}
        if s.outcome == "timeout":
            return {"timeout": -2.0 * r.k}
        return {"progress": exponential_reward(r.avg_delta, r.alpha1, r.beta, r.epsilon)}


@REWARDS.register("linear")
class LinearReward(RewardMode):
    """The template's: +k on a win, -loss on any loss (timeout included), otherwise
    scale <d> + offset."""

    needs_tube = True

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        if s.outcome == "win":
            return {"win": r.k}
        if s.outcome is not None:
            return {s.outcome: -(r.k if r.loss is None else r.loss)}
        return {"progress": r.scale * r.avg_delta + r.offset}


@REWARDS.register("sparse")
class SparseReward(RewardMode):
    """1 on a winning step, 0 otherwise."""

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        return {"win": 1.0 if s.outcome == "win" else 0.0}


@REWARDS.register("shaped")
class ShapedReward(RewardMode):
    """-d: the distance after the step."""

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        return {"distance": -s.distance}


@REWARDS.register("misshaped")
class MisshapedReward(RewardMode):
    """misshape_gain (d_{t-1} - d_t): approach speed, the lesson's trap (circling pays)."""

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        return {"approach_speed": r.misshape_gain * (s.prev_distance - s.distance)}


@REWARDS.register("potential")
class PotentialReward(RewardMode):
    """sparse + gamma Phi(s') - Phi(s) with Phi = -d, and Phi = 0 in an absorbing state."""

    @staticmethod
    def terms(r: Reward, s: Step) -> dict[str, float]:
        phi_next = 0.0 if s.absorbing else -s.distance
        win = 1.0 if s.outcome == "win" else 0.0
        return {"win": win, "shaping": r.gamma * phi_next - (-s.prev_distance)}


@dataclass
class Reward:
    """One episode's reward: the parameters every mode reads, and the low-pass state and the
    previous distance. Instance attributes are plain data (a checkpoint saves them)."""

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
            raise ValueError(f"reward must be one of {REWARDS.names()}, got {self.mode!r}")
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

    def __call__(
        self,
        outcome: str | None,
        distance: float,
        t: int,
        absorbing: bool | None = None,
        **seen,
    ) -> tuple[float, dict]:
        """Reward of step ``t`` (1-based, the winning step included) that ended ``distance``
        metres from the target with ``outcome`` (None while the episode goes on);
        ``absorbing``: whether that outcome is terminal (default: TERMINAL, the tube's);
        ``seen``: the rest of the Step (links, probe_min_x, tube_min_x) where the task has it."""
        delta = self.prev_distance - distance  # > 0 when approaching
        self.avg_delta = low_pass(self.avg_delta, delta, self.alpha)
        mode = REWARDS[self.mode]
        if mode.float32_average:
            self.avg_delta = float(np.float32(self.avg_delta))
        prev, self.prev_distance = self.prev_distance, distance
        absorbing = outcome in TERMINAL if absorbing is None else absorbing
        step = Step(outcome, distance, prev, t, absorbing, **seen)
        terms = mode.terms(self, step)
        return float(sum(terms.values())), terms


def loss_of(r: Reward) -> float:
    """The size of a loss where a mode has one: reward_loss, or K when it is null."""
    return r.k if r.loss is None else r.loss
