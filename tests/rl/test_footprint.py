"""What the shared replay holds at reach_sac_pixels' size (issue 38: ≤ 0.6 GB at 40,000
transitions, against ~2.9 GB for the stack replay SAC and TD3 kept), measured from the arrays'
nbytes: np.zeros maps the frames without touching them, so nothing near 0.6 GB is written."""

import numpy as np
import pytest
import torch

from pixelreach.cli.checks import config_of
from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.replay_size import replay_nbytes
from pixelreach.sac.footprint import footprint

TARGET = 0.6e9  # bytes


def sac_replay(capacity: int, frame: tuple[int, ...], dof: int, n_step: int) -> ReplayMemory:
    """The replay OffPolicyAgent builds from pixels (sac/base.py)."""
    return ReplayMemory(
        capacity,
        frame,
        np.random.default_rng(0),
        dtype=np.uint8,
        action_shape=(dof,),
        action_dtype=np.float32,
        reward_dtype=np.float64,
        rows=True,
        window=n_step,
    )


@pytest.fixture(scope="module")
def preset():
    cfg = config_of(["+experiment=reach_sac_pixels"])
    cam = cfg.env.camera
    assert (cam.height, cam.width, cfg.env.camera2) == (64, 64, None)
    assert (cfg.agent.replay_size, cfg.agent.frame_stack, cfg.agent.n_step) == (40_000, 3, 3)
    return cfg


def test_the_reach_sac_pixels_replay_is_under_0_6_gb(preset):
    a = preset.agent
    replay = sac_replay(a.replay_size, (64, 64, 3), preset.env.dof, a.n_step)
    measured = replay.nbytes
    assert measured <= TARGET
    assert measured == replay_nbytes(
        a.replay_size,
        (64, 64, 3),
        np.uint8,
        action_shape=(preset.env.dof,),
        action_dtype=np.float32,
        reward_dtype=np.float64,
        rows=True,
        window=a.n_step,
    )
    # the footprint preflight reports is the same number
    (part,) = [p for p in footprint(a, preset.env).memory if p.what == "replay"]
    assert part.amount == measured
    # the stack replay it replaced: s and s' stacks (64 x 64 x 9 uint8) in every row
    old = a.replay_size * (2 * 64 * 64 * 9 + (preset.env.dof + 2) * 4 + 1)  # + r, γ^k, done
    assert old > 2.9e9 and measured < old / 5


def test_a_full_replays_checkpoint_is_no_larger_than_the_replay():
    """state_dict holds the slots used, once: at most nbytes, so the 40,000-transition
    checkpoint stays under 0.6 GB too (checked here on a small ring filled past wrapping)."""
    replay = sac_replay(300, (8, 8, 3), 2, 3)
    rng = np.random.default_rng(1)
    for _ in range(40):
        replay.add_first(rng.integers(0, 256, (8, 8, 3), dtype=np.uint8))
        for t in range(20):
            frame = rng.integers(0, 256, (8, 8, 3), dtype=np.uint8)
            replay.add(rng.uniform(-1, 1, 2), float(rng.standard_normal()), frame, False, t == 19)
    assert len(replay) == 300
    state = replay.state_dict()
    tensors = sum(v.numel() * v.element_size() for v in state.values() if torch.is_tensor(v))
    assert tensors == replay.nbytes
