"""Gymnasium's time limit and the env's own timeout, kept as one number.

``gymnasium.make("PixelReach-v0")`` wraps the env in TimeLimit(100), the registered
max_episode_steps. The env's timeout (outcome "timeout", penalty -2K, t_max of the win reward)
is its own ``max_steps``. This wrapper, applied by make() just outside TimeLimit, reconciles the
two when the env is made: ``max_episode_steps=N`` sets the env's max_steps to N; ``max_steps=N``
alone sets the time limit to N. So the episode ends the report's way at step N either way, and
``env.spec.max_episode_steps`` says N.
"""

from __future__ import annotations

import gymnasium as gym
from gymnasium.wrappers import TimeLimit

REGISTERED_STEPS = 100


class AdoptTimeLimit(gym.Wrapper, gym.utils.RecordConstructorArgs):
    def __init__(self, env: gym.Env):
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)
        limit, base = _time_limit(env), env.unwrapped
        if limit is None or limit._max_episode_steps == base.max_steps:
            return
        explicit_steps = "max_steps" in (base.spec.kwargs if base.spec else {})
        if explicit_steps and limit._max_episode_steps == REGISTERED_STEPS:
            limit._max_episode_steps = base.max_steps
        else:
            base.set_max_steps(limit._max_episode_steps)


def _time_limit(env: gym.Env) -> TimeLimit | None:
    while isinstance(env, gym.Wrapper):
        if isinstance(env, TimeLimit):
            return env
        env = env.env
    return None
