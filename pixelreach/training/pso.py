"""Particle swarm search as a sampler for Hydra's Optuna sweeper (``hydra/sweeper/sampler=pso``).

Glue only: the swarm is nevergrad's PSO, driven through its ask/tell interface; the study's
bookkeeping (trials, best value, optimization_results.yaml) is Optuna's; the launching is
Hydra's, so any launcher (joblib, submitit, Ray) runs the trials. The swarm moves in the unit
cube, one coordinate per searched key; each coordinate maps onto its key's distribution as the
sweeper parses it from ``hydra.sweeper.params`` (log scales, integers and choices included).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np
import optuna
from optuna.distributions import (
    BaseDistribution,
    CategoricalDistribution,
    DiscreteUniformDistribution,
    IntLogUniformDistribution,
    IntUniformDistribution,
    LogUniformDistribution,
    UniformDistribution,
)
from optuna.samplers import BaseSampler, RandomSampler
from optuna.trial import FrozenTrial, TrialState


def parse_space(params: Mapping[str, Any]) -> dict[str, BaseDistribution]:
    """``hydra.sweeper.params`` as the Optuna sweeper reads it: key -> distribution (fixed
    values, which the sweeper passes on unsearched, are left out)."""
    from hydra_plugins.hydra_optuna_sweeper._impl import create_params_from_overrides

    space, _fixed = create_params_from_overrides([f"{k}={v}" for k, v in params.items()])
    return space


def from_unit(dist: BaseDistribution, u: float) -> Any:
    """The value at ``u`` in [0, 1] along ``dist`` (a log scale for the log distributions; an
    integer, a step or a choice rounded to the nearest one that ``dist`` holds)."""
    u = min(max(float(u), 0.0), 1.0)
    if isinstance(dist, CategoricalDistribution):
        return dist.choices[min(int(u * len(dist.choices)), len(dist.choices) - 1)]
    if isinstance(dist, (LogUniformDistribution, IntLogUniformDistribution)):
        low, high = math.log(dist.low), math.log(dist.high)
        value = min(max(math.exp(low + u * (high - low)), dist.low), dist.high)
        return int(min(max(round(value), dist.low), dist.high)) if _integer(dist) else value
    if isinstance(dist, (IntUniformDistribution, DiscreteUniformDistribution)):
        step = dist.step if isinstance(dist, IntUniformDistribution) else dist.q
        value = dist.low + step * round(u * (dist.high - dist.low) / step)
        return int(value) if _integer(dist) else min(value, dist.high)
    if isinstance(dist, UniformDistribution):
        return min(dist.low + u * (dist.high - dist.low), dist.high)
    raise NotImplementedError(f"pso: no unit-cube mapping for {type(dist).__name__}")


def _integer(dist: BaseDistribution) -> bool:
    return isinstance(dist, (IntUniformDistribution, IntLogUniformDistribution))


class PSOSampler(BaseSampler):
    """Each trial is one particle position that nevergrad's PSO asked for; its score is told back
    when the trial ends (a failed trial, whose score is unknown, as the worst loss). A key
    searched from the command line rather than ``hydra.sweeper.params`` is outside the swarm's
    space and drawn at random."""

    def __init__(
        self,
        search_space: Mapping[str, Any],
        seed: int | None = None,
        popsize: int = 8,
        budget: int | None = None,
        num_workers: int = 1,
    ):
        import nevergrad as ng

        self._space = parse_space(search_space)
        cube = ng.p.Array(shape=(max(len(self._space), 1),), lower=0.0, upper=1.0)
        cube.random_state = np.random.RandomState(seed)
        pso = ng.families.ConfPSO(popsize=popsize)
        self._swarm = pso(parametrization=cube, budget=budget, num_workers=num_workers)
        self._asked: dict[int, Any] = {}  # trial number -> the particle it evaluates
        self._random = RandomSampler(seed=seed)

    def reseed_rng(self) -> None:
        self._random.reseed_rng()

    def infer_relative_search_space(
        self, study: optuna.Study, trial: FrozenTrial
    ) -> dict[str, BaseDistribution]:
        return dict(self._space)

    def sample_relative(
        self, study: optuna.Study, trial: FrozenTrial, search_space: dict[str, BaseDistribution]
    ) -> dict[str, Any]:
        if not search_space:
            return {}
        particle = self._swarm.ask()
        self._asked[trial.number] = particle
        return {
            name: from_unit(dist, u)
            for (name, dist), u in zip(self._space.items(), particle.value, strict=False)
        }

    def sample_independent(
        self, study: optuna.Study, trial: FrozenTrial, name: str, dist: BaseDistribution
    ) -> Any:
        return self._random.sample_independent(study, trial, name, dist)

    def after_trial(
        self,
        study: optuna.Study,
        trial: FrozenTrial,
        state: TrialState,
        values: list[float] | None,
    ) -> None:
        particle = self._asked.pop(trial.number, None)
        if particle is None:
            return
        score = values[0] if state == TrialState.COMPLETE and values else math.nan
        import nevergrad as ng

        if not math.isfinite(score):
            loss = math.inf  # nevergrad clips it to a loss worse than every finite one
        else:
            maximize = study.direction == optuna.study.StudyDirection.MAXIMIZE
            loss = -score if maximize else score
        with warnings.catch_warnings():  # the clipping's warning: an unscored trial is expected
            warnings.simplefilter("ignore", ng.errors.LossTooLargeWarning)
            self._swarm.tell(particle, loss)
