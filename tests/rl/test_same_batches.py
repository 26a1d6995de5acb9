"""The shared slot replay against frozen copies of the replays it replaced (issue 38): until it
wraps, the same seed draws the same transitions and gets the same batches, bit for bit, so
every seeded figure stays. SAC and TD3 through the agent's own storing path, the DQN through
its replay and batch builders."""

import gymnasium as gym
import numpy as np
import pytest

from pixelreach.dqn.sampling import build_batch
from pixelreach.rl.replay import ReplayMemory
from pixelreach.rl.stacks import discount_powers, row_batch
from pixelreach.sac import SACAgent, SACConfig, TD3Agent, TD3Config

from . import reference_dqn
from .reference_sac import ReferenceAgentReplay

FRAME = (29, 30, 3)  # the smallest the pixel agents' trunk takes
STATE = (4,)
ACTION = (2,)
# (length, how it ends): terminated, truncated, or left open by the next begin_episode
EPISODES = [(5, "term"), (1, "term"), (7, "trunc"), (4, "open"), (2, "trunc"), (9, "term")]
EPISODES += [(3, "open"), (1, "trunc"), (6, "term")]


def same_bits(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        x, y = np.asarray(a[key]), np.asarray(b[key])
        assert (x.dtype, x.shape) == (y.dtype, y.shape), key
        assert x.tobytes() == y.tobytes(), key  # bit for bit: -0.0 and NaN included


def steps(obs_shape, seed: int):
    """(kind, payload) events of EPISODES with random observations, actions and float64
    rewards (most not float32-exact, so a sum in the wrong precision shows)."""
    rng = np.random.default_rng(seed)

    def obs():
        if len(obs_shape) == 3:
            return rng.integers(0, 256, obs_shape, dtype=np.uint8)
        return rng.standard_normal(obs_shape).astype(np.float32)

    for length, end in EPISODES:
        yield "begin", obs()
        for t in range(length):
            last = t == length - 1
            action = rng.uniform(-1, 1, ACTION).astype(np.float32)
            reward = float(rng.standard_normal())
            terminated, truncated = last and end == "term", last and end == "trunc"
            yield "step", (action, reward, obs(), terminated, truncated)


AGENTS = {"sac": (SACAgent, SACConfig), "td3": (TD3Agent, TD3Config)}


@pytest.mark.parametrize("kind", sorted(AGENTS))
@pytest.mark.parametrize("frame_stack", [1, 3])
@pytest.mark.parametrize("n_step", [1, 3])
@pytest.mark.parametrize("obs", ["pixels", "state"])
@pytest.mark.parametrize("gamma", [0.99, 0.98])
def test_sac_and_td3_draw_the_same_batches_as_the_stack_replay(
    kind, frame_stack, n_step, obs, gamma
):
    if obs == "state" and frame_stack > 1:
        pytest.skip("frame stacks are for pixels only")
    shape = FRAME if obs == "pixels" else STATE
    space = (
        gym.spaces.Box(0, 255, shape, np.uint8)
        if obs == "pixels"
        else gym.spaces.Box(-np.inf, np.inf, shape, np.float32)
    )
    agent_cls, cfg_cls = AGENTS[kind]
    pixel_keys = {"frame_stack": frame_stack, "feature_dim": 4} if obs == "pixels" else {}
    cfg = cfg_cls(
        hidden_sizes=(8,),
        replay_size=200,
        learning_starts=10,
        n_step=n_step,
        gamma=gamma,
        batch_size=4,
        **pixel_keys,
    )
    agent = agent_cls(space, gym.spaces.Box(-1, 1, ACTION, np.float32), cfg, seed=0)
    old = ReferenceAgentReplay(200, shape, ACTION, None, n_step, gamma, frame_stack)
    for i, (event, payload) in enumerate(steps(shape, seed=1)):
        for store in (agent, old):
            if event == "begin":
                store.begin_episode(payload)
            else:
                store.observe(*payload)
        assert len(agent.replay) == len(old.replay)  # rows lag the steps alike
        if len(agent.replay):
            agent.replay.rng = np.random.default_rng(i)
            old.replay.rng = np.random.default_rng(i)
            new = row_batch(agent.replay, 64, frame_stack if obs == "pixels" else 1, n_step, gamma)
            same_bits(new, old.replay.sample(64))
    assert len(agent.replay) == sum(length for length, _ in EPISODES)  # every step a row


def fill_dqn(replays, seed: int) -> None:
    for event, payload in steps(FRAME, seed):
        for replay in replays:
            if event == "begin":
                replay.add_first(payload)
            else:
                action, reward, nxt, terminated, truncated = payload
                replay.add(int(action[0] > 0), reward, nxt, terminated, truncated)


@pytest.mark.parametrize("frame_stack", [1, 3])
@pytest.mark.parametrize("n_step", [1, 3])
@pytest.mark.parametrize("gamma", [0.99, 0.9])
def test_the_dqn_draws_the_same_batches_as_its_old_replay(frame_stack, n_step, gamma):
    new = ReplayMemory(200, FRAME, np.random.default_rng(3))
    old = reference_dqn.ReplayMemory(200, FRAME, np.random.default_rng(3))
    fill_dqn([new, old], seed=2)
    assert len(new) == len(old)
    for _ in range(3):
        same_bits(new.sample(16), old.sample(16))
        slots = new._sample_valid(16)
        assert np.array_equal(slots, old._sample_valid(16))
        same_bits(
            build_batch(new, slots, frame_stack, n_step, gamma),
            reference_dqn.build_batch(old, slots, frame_stack, n_step, gamma),
        )
        same_bits(new.sample_sequences(8, 4), old.sample_sequences(8, 4))


def test_each_agent_keeps_its_own_powers_of_gamma():
    """SAC's rows took gamma ** m, the DQN multiplied: for the gammas in use the two differ
    in the last bit, so one rule for both would move one agent's seeded figures."""
    product, power = discount_powers(0.99, 3, by_pow=False), discount_powers(0.99, 3, True)
    assert power[3] == 0.99**3 and product[3] == 0.99 * 0.99 * 0.99
    assert power[3] != product[3]
    assert discount_powers(0.98, 5, True)[5] != discount_powers(0.98, 5, False)[5]
    assert np.array_equal(power[:3], product[:3])  # 1, γ, γ² agree
