"""Golden rollouts: the default env's frames, rewards, flags and infos are bit-identical to those
recorded before the point-reach task, the moving/annulus tube and the second camera were added.
(The torque digest was added later, computed by this file on the code before those changes.)

The bits depend on the CPU (tests/cpu.py): the digests are kept per CPU family, each computed by
this file on one machine of it, on the code of the commit that recorded the first ones."""

import hashlib

import numpy as np
import pytest

from pixelreach.env import PixelReachEnv
from tests.cpu import cpu_family

# sha256 of a 200-step seeded random rollout (seed 7, resets included); see digest() below.
GOLDEN = {
    # an Intel Xeon (Sapphire Rapids), AVX-512
    "avx512": {
        "default": "f9bf6a5dd9df02775bb8bfd8dc74d4eb87047d359f043a0b2aa0c4479c7dc6ac",
        "randomized": "6ac189c6c24642d46805425fae97ce80695b72039fd657faa0cc4b2406b46a41",
        "velocity_dof3": "e8cd85c9280d559a05e6eab24dfc38f2cffdcb4fb926514c1980bc98e1b5f879",
        "torque_state": "949345f22918c1e86d2ba0d20ef986e752c63a1661ad7bf8a27e9c31c995f45f",
    },
    # an AMD EPYC (Zen 1), AVX2. Its torque digest is that of the code after the joint-limit
    # change: on this CPU the code before it already rounded differently (the AVX-512 one
    # could not tell them apart), so this one guards only against later changes.
    "avx2": {
        "default": "270c403315429bd1a59cadabb56367680d6ab94b7b0c7e5c688a15112c0fcc51",
        "randomized": "008680bdeffc09c6e8b1895d25846e59800d376b7f80b888adb4c1e090c60c57",
        "velocity_dof3": "61258206f7f6f7477c5b56d1a8f1afbb8cab3d6483ae1c57efd81432187f2deb",
        "torque_state": "bb4919c3fd81edf4ea6ad23beb2b1461834f7c8262fd065c8c25dde04477acca",
    },
}
CONFIGS = {
    "default": {},
    "randomized": {"target_randomize": True},
    "velocity_dof3": {"control": "velocity", "dof": 3},
    "torque_state": {"control": "torque", "obs": "state"},
}


def random_action(env, rng):
    if env.cfg.control == "torque":
        return rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
    return int(rng.integers(env.action_space.n))


def digest(env: PixelReachEnv, seed: int = 7, steps: int = 200) -> str:
    rng = np.random.default_rng(seed)
    h = hashlib.sha256()

    def record(obs, info):
        h.update(np.ascontiguousarray(obs).tobytes())
        h.update(repr((info["outcome"], info["step"], info["target_x"])).encode())
        h.update(np.array([info["distance"], info["tip_speed"]], np.float64).tobytes())
        h.update(np.asarray(info["angles"], np.float64).tobytes())

    record(*env.reset(seed=seed))
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(random_action(env, rng))
        record(obs, info)
        h.update(np.array([reward], np.float64).tobytes() + bytes([terminated, truncated]))
        if terminated or truncated:
            record(*env.reset())
    return h.hexdigest()


@pytest.mark.parametrize("name", list(CONFIGS))
def test_seeded_rollout_is_bit_identical(make_env, name):
    assert digest(make_env(**CONFIGS[name])) == GOLDEN[cpu_family()][name]
