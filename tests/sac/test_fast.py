"""The hand-written updates (sac/fast.py) against autograd (agent.backward=autograd, the
losses as the papers write them): from the same agent and the same batches, the same parameters,
bit for bit, after every update."""

import pytest
import torch

from pixelreach.sac.fast import minimum_backward

from .common import ENVS, make_agent, run
from .point_env import PointGoalEnv


def learned_tensors(agent) -> dict[str, torch.Tensor]:
    out = {}
    for name, net in agent._modules().items():  # the encoders too, from pixels
        out |= {f"{name}.{k}": v for k, v in net.state_dict().items()}
    return out | {name: getattr(agent, name) for name in agent._TENSORS}


# batch 24: a mean's 1/N that is not a power of two; 2 updates per step: the first one's
# figures are skipped
@pytest.mark.parametrize(
    "obs_kind, batch, updates_per_step",
    [("state", 16, 1), ("state", 24, 1), ("state", 16, 2), ("pixels", 16, 1)]
    + [pytest.param("pixels", 24, 2, marks=pytest.mark.slow)],
)
@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_updates_equal_autograds_bit_for_bit(kind, obs_kind, batch, updates_per_step):
    """agent.backward=manual (the default) against autograd, from the same agent and batches:
    the same parameters after every update, and the same logged figures. From pixels the
    critics' gradient reaches the encoder by hand, then through autograd's convolutions."""
    env = ENVS[obs_kind]()
    cfg = {"batch_size": batch, "updates_per_step": updates_per_step}
    by_hand = make_agent(kind, env, **cfg)
    by_autograd = make_agent(kind, env, **cfg, backward="autograd")
    run(by_hand, env, 60, learn=False)
    run(by_autograd, env, 60, learn=False)
    for _ in range(8):
        figures = by_hand.learn()
        assert by_autograd.learn() == figures
        expected = learned_tensors(by_autograd)
        for name, value in learned_tensors(by_hand).items():
            assert torch.equal(value, expected[name]), name


@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_a_seeded_run_learns_the_same_either_way(kind):
    env = PointGoalEnv()
    figures = {}
    for backward in ("manual", "autograd"):
        agent = make_agent(kind, env, backward=backward)
        figures[backward] = run(agent, env, 150, seed=3)[1]
    assert figures["manual"] == figures["autograd"] and any(figures["manual"])


def test_the_backward_switch_refuses_other_values():
    with pytest.raises(ValueError, match="backward='numeric' must be one of"):
        make_agent("sac", backward="numeric")


def test_minimum_backward_sends_the_gradient_to_the_smaller_and_halves_ties():
    a = torch.tensor([1.0, 2.0, 3.0], requires_grad=True)
    b = torch.tensor([2.0, 2.0, 1.0], requires_grad=True)
    grad = torch.tensor([1.0, 4.0, 8.0])
    torch.min(a, b).backward(grad)
    da, db = minimum_backward(grad, a.detach(), b.detach())
    assert torch.equal(da, a.grad) and torch.equal(db, b.grad)
    assert da.tolist() == [1.0, 2.0, 0.0] and db.tolist() == [0.0, 2.0, 8.0]


@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_the_readable_update_comes_first(kind: str) -> None:
    """sac.py and td3.py hold the autograd update in about 25 lines; the aten calls of the
    hand-written one live in fast.py alone."""
    import inspect

    from pixelreach.sac import fast, sac, td3

    module = {"sac": sac, "td3": td3}[kind]
    agent = {"sac": sac.SACAgent, "td3": td3.TD3Agent}[kind]
    assert len(inspect.getsource(agent._update).splitlines()) <= 30
    assert "aten" not in inspect.getsource(module)
    assert "aten" in inspect.getsource(fast)
