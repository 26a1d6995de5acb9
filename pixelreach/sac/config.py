"""Hyperparameters of the SAC and TD3 agents, with the papers' defaults.

SAC: Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and Applications" (its hyperparameter
table). TD3: Fujimoto et al. 2018, "Addressing Function Approximation Error in Actor-Critic
Methods"; where the authors' later code changed a paper value (lr, batch, network width), the
later value is the default and the field's docstring says so.

validate() raises ValueError("<field>=<value!r> <bound>"); callers add their own prefix.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Real
from typing import Any


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _fail(name: str, value: Any, bound: str) -> ValueError:
    return ValueError(f"{name}={value!r} {bound}")


def _check_real(name: str, value: Any, low: float, high: float, closed: str) -> None:
    """value in the interval (low, high) with ``closed`` one of "()", "[)", "(]", "[]".

    NaN fails every comparison and an infinite bound is always open, so both are refused.
    """
    real = isinstance(value, Real) and not isinstance(value, bool)
    lo_ok = real and (value >= low if closed[0] == "[" else value > low)
    hi_ok = real and (value <= high if closed[1] == "]" else value < high)
    if not (lo_ok and hi_ok):
        lo = "-inf" if low == -math.inf else f"{low:g}"
        hi = "inf" if high == math.inf else f"{high:g}"
        raise _fail(name, value, f"must be in {closed[0]}{lo}, {hi}{closed[1]}")


def _check_int(name: str, value: Any, low: int) -> None:
    if not _is_int(value) or value < low:
        raise _fail(name, value, f"must be an integer >= {low}")


@dataclass
class OffPolicyConfig:
    """Fields shared by the off-policy actor-critic agents; nothing about the environment."""

    lr: float = 3e-4
    """Adam learning rate of every network and of log alpha (per optimizer step); SAC: 3e-4."""
    batch_size: int = 256
    """Transitions per gradient update (transitions); SAC: 256."""
    replay_size: int = 1_000_000
    """Replay capacity (transitions); 10^6 in both papers."""
    gamma: float = 0.99
    """Discount factor per agent step (dimensionless, in [0, 1]); 0.99 in both papers."""
    tau: float = 0.005
    """Polyak weight of the online net in each target update (fraction per update); 0.005."""
    hidden_sizes: tuple[int, ...] = (256, 256)
    """Hidden layer widths of the actor and of each critic (units); SAC: two layers of 256."""
    learning_starts: int = 10_000
    """Agent steps of uniform random actions before learning starts (agent steps); TD3: 10^4."""
    updates_per_step: int = 1
    """Gradient updates per learn() call, i.e. per agent step (count); 1 in both papers."""

    def validate(self) -> OffPolicyConfig:
        """Raise ValueError naming the first bad field; return self for chaining."""
        _check_real("lr", self.lr, 0.0, math.inf, "()")
        _check_int("batch_size", self.batch_size, 1)
        _check_int("replay_size", self.replay_size, 1)
        if self.batch_size > self.replay_size:
            raise _fail("batch_size", self.batch_size, f"must be <= replay_size={self.replay_size}")
        _check_real("gamma", self.gamma, 0.0, 1.0, "[]")
        _check_real("tau", self.tau, 0.0, 1.0, "(]")
        sizes = self.hidden_sizes
        if (
            not isinstance(sizes, Sequence)
            or isinstance(sizes, str)
            or not sizes
            or not all(_is_int(n) and n >= 1 for n in sizes)
        ):
            raise _fail("hidden_sizes", sizes, "must be a non-empty sequence of integers >= 1")
        _check_int("learning_starts", self.learning_starts, 0)
        _check_int("updates_per_step", self.updates_per_step, 1)
        return self


@dataclass
class SACConfig(OffPolicyConfig):
    """SAC with twin critics and automatic entropy tuning (Haarnoja et al. 2018)."""

    autotune: bool = True
    """Learn alpha so the entropy tracks target_entropy (flag); False keeps alpha_init."""
    alpha_init: float = 1.0
    """Entropy temperature at the start (reward units per nat of entropy); log alpha = 0."""
    target_entropy: float | None = None
    """Entropy the tuning aims for (nats); None = -dim(A), the paper's heuristic."""
    log_std_min: float = -20.0
    """Lower clamp of the Gaussian's log standard deviation (log of pre-tanh action units)."""
    log_std_max: float = 2.0
    """Upper clamp of the Gaussian's log standard deviation (log of pre-tanh action units)."""

    def validate(self) -> SACConfig:
        super().validate()
        if not isinstance(self.autotune, bool):
            raise _fail("autotune", self.autotune, "must be a bool")
        _check_real("alpha_init", self.alpha_init, 0.0, math.inf, "()")
        if self.target_entropy is not None:
            _check_real("target_entropy", self.target_entropy, -math.inf, math.inf, "()")
        _check_real("log_std_min", self.log_std_min, -math.inf, math.inf, "()")
        _check_real("log_std_max", self.log_std_max, -math.inf, math.inf, "()")
        if not self.log_std_max > self.log_std_min:
            bound = f"must be > log_std_min={self.log_std_min!r}"
            raise _fail("log_std_max", self.log_std_max, bound)
        return self


@dataclass
class TD3Config(OffPolicyConfig):
    """TD3 (Fujimoto et al. 2018). The paper used lr 1e-3, batch 100 and 400-300 units; the
    inherited defaults (3e-4, 256, 256-256) are the authors' later code's."""

    policy_noise: float = 0.2
    """Std of the Gaussian noise on the target policy's action (action units); 0.2."""
    noise_clip: float = 0.5
    """The target policy noise is clipped to +-noise_clip (action units); 0.5."""
    policy_delay: int = 2
    """Critic updates per actor and target update (updates); 2."""
    exploration_noise: float = 0.1
    """Std of the Gaussian noise added to the actor when acting (action units); 0.1."""

    def validate(self) -> TD3Config:
        super().validate()
        _check_real("policy_noise", self.policy_noise, 0.0, math.inf, "[)")
        _check_real("noise_clip", self.noise_clip, 0.0, math.inf, "[)")
        _check_int("policy_delay", self.policy_delay, 1)
        _check_real("exploration_noise", self.exploration_noise, 0.0, math.inf, "[)")
        return self
