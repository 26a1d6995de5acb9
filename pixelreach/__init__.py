"""pixelreach: a PyBullet port of the Udacity Deep RL arm, learned from 64x64 frames with a DQN."""

import signal as _signal

from pixelreach.training.startup import SIGNALS as _STOP_SIGNALS

# The stop signals (Ctrl-C, SIGTERM, SIGHUP, ...) wait while gymnasium (and numpy under it)
# loads: one landing inside a compiled module's import can be swallowed, or turn into an
# ImportError. The mask before comes back after, and a signal that came meanwhile is delivered
# then. (train.py and evaluate.py hold them back themselves, from their first line until the
# app's handlers are up.)
_masked = None
if hasattr(_signal, "pthread_sigmask"):  # POSIX; Windows has no signal masks
    _masked = _signal.pthread_sigmask(_signal.SIG_BLOCK, _STOP_SIGNALS)
try:
    import gymnasium as gym
    from gymnasium.envs.registration import WrapperSpec
finally:
    if _masked is not None:
        _signal.pthread_sigmask(_signal.SIG_SETMASK, _masked)

__version__ = "0.1.0"


def load(run, device: str = "cpu"):
    """A trained run's policy in one line: ``policy = pixelreach.load("outputs/runs/<run>")``,
    then ``env = policy.make_env()``, ``policy.reset()`` at each reset, ``policy.act(obs)``.
    Any agent (dqn, dqn_original, sac, td3); see pixelreach.training.policy.Policy."""
    from pixelreach.training.policy import load as load_run  # torch loads on first use only

    return load_run(run, device)


if "PixelReach-v0" not in gym.registry:
    gym.register(
        id="PixelReach-v0",
        entry_point="pixelreach.env:PixelReachEnv",
        max_episode_steps=100,  # env.max_steps's default; pixelreach.timelimit keeps them equal
        additional_wrappers=(
            WrapperSpec("AdoptTimeLimit", "pixelreach.timelimit:AdoptTimeLimit", {}),
        ),
    )
