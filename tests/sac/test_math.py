"""The mathematics: the tanh change of variables, Polyak averaging, TD3's target smoothing,
the entropy-temperature gradient and the bootstrap target."""

import math

import pytest
import torch

from pixelreach.rl import polyak_update, td_target
from pixelreach.sac.actor_critic import (
    DeterministicActor,
    SquashedGaussianActor,
    TwinQ,
    squashed_gaussian_log_prob,
    tanh_log_abs_det,
)
from pixelreach.sac.sac import alpha_loss
from pixelreach.sac.td3 import target_policy_noise


def test_tanh_log_prob_matches_a_numeric_change_of_variables():
    g = torch.Generator().manual_seed(0)
    mean = torch.randn(64, 3, generator=g, dtype=torch.float64)
    log_std = torch.rand(64, 3, generator=g, dtype=torch.float64) * 2 - 1.5
    u = mean + log_std.exp() * torch.randn(64, 3, generator=g, dtype=torch.float64)
    # log p_a(a) = log p_u(u) - log |det da/du|; tanh is elementwise, so the Jacobian is
    # diagonal and its entries are taken here by central differences.
    h = 1e-6
    jac = (torch.tanh(u + h) - torch.tanh(u - h)) / (2 * h)
    gaussian = torch.distributions.Normal(mean, log_std.exp()).log_prob(u).sum(-1)
    expected = gaussian - jac.log().sum(-1)
    assert torch.allclose(squashed_gaussian_log_prob(u, mean, log_std), expected, atol=1e-6)


def test_full_jacobian_log_det_equals_the_diagonal_formula():
    u = torch.linspace(-3, 3, 5, dtype=torch.float64)
    jac = torch.autograd.functional.jacobian(torch.tanh, u)
    assert torch.allclose(torch.logdet(jac), tanh_log_abs_det(u).sum())


def test_squashed_density_integrates_to_one_over_the_action_interval():
    a = torch.linspace(-1, 1, 400_001, dtype=torch.float64)[1:-1]
    u = torch.atanh(a)
    mean, log_std = torch.tensor([[0.4]]), torch.tensor([[math.log(0.8)]])
    density = squashed_gaussian_log_prob(u[:, None], mean.double(), log_std.double()).exp()
    assert torch.trapezoid(density, a).item() == pytest.approx(1.0, abs=1e-4)


def test_tanh_correction_is_finite_far_in_the_tails():
    u = torch.tensor([-40.0, -12.0, 0.0, 12.0, 40.0])
    exact = torch.log(4.0 / (u.double().exp() + (-u.double()).exp()) ** 2)
    got = tanh_log_abs_det(u)
    assert torch.isfinite(got).all()
    assert torch.allclose(got.double(), exact, rtol=1e-5)
    assert not torch.isfinite(torch.log(1 - torch.tanh(u) ** 2)).all()  # the naive form fails


def test_actor_samples_are_squashed_reproducible_and_leave_the_global_rng():
    actor = SquashedGaussianActor(4, 2, (16,), log_std_min=-5.0, log_std_max=1.0)
    obs = torch.randn(256, 4)
    before = torch.get_rng_state()
    a1, lp1 = actor.sample(obs, torch.Generator().manual_seed(3))
    a2, lp2 = actor.sample(obs, torch.Generator().manual_seed(3))
    assert torch.equal(torch.get_rng_state(), before)
    assert torch.equal(a1, a2) and torch.equal(lp1, lp2)
    assert a1.shape == (256, 2) and lp1.shape == (256,)
    assert a1.abs().max() <= 1.0
    _, log_std = actor(obs * 1e3)
    assert log_std.min() >= -5.0 and log_std.max() <= 1.0
    assert torch.equal(actor.deterministic(obs), torch.tanh(actor(obs)[0]))


def test_deterministic_actor_and_twin_critic_shapes():
    actor, critic = DeterministicActor(4, 2, (8, 8)), TwinQ(4, 2, (8, 8))
    obs = torch.randn(5, 4) * 100
    action = actor(obs)
    assert action.shape == (5, 2) and action.abs().max() <= 1.0
    q1, q2 = critic(obs, action)
    assert q1.shape == q2.shape == (5,) and not torch.equal(q1, q2)  # independent inits
    assert torch.equal(critic.first(obs, action), q1)


def test_polyak_update_moves_tau_of_the_way():
    source, target = torch.nn.Linear(3, 2), torch.nn.Linear(3, 2)
    before = [p.clone() for p in target.parameters()]
    polyak_update(target, source, 0.25)
    for t, b, s in zip(target.parameters(), before, source.parameters(), strict=True):
        assert torch.allclose(t, 0.75 * b + 0.25 * s)
    polyak_update(target, source, 1.0)  # tau = 1 is a hard copy
    for t, s in zip(target.parameters(), source.parameters(), strict=True):
        assert torch.equal(t, s)
    assert all(p.grad is None for p in target.parameters())


def test_target_policy_noise_is_clipped_to_the_noise_clip():
    g = torch.Generator().manual_seed(0)
    noise = target_policy_noise((20_000, 2), std=1.0, clip=0.5, generator=g)
    assert noise.abs().max().item() == 0.5  # clipping happens and goes no further
    # P(|N(0, 1)| > 0.5) = 0.617: that share sits exactly on the clip
    assert (noise.abs() == 0.5).float().mean().item() == pytest.approx(0.617, abs=0.01)
    mild = target_policy_noise((20_000, 2), std=0.2, clip=0.5, generator=g)
    assert mild.std().item() == pytest.approx(0.2, rel=0.03)  # ~1% clipped at 2.5 sigma
    assert mild.abs().max().item() <= 0.5


@pytest.mark.parametrize(
    "log_prob, direction",
    [(2.0, +1), (-3.0, -1)],  # target -1 nat: entropy -2 is too low, 3 too high
    ids=["entropy-below-target-raises-alpha", "entropy-above-target-lowers-alpha"],
)
def test_entropy_tuning_gradient_sign(log_prob, direction):
    log_alpha = torch.zeros((), requires_grad=True)
    alpha_loss(log_alpha, torch.full((8,), log_prob), target_entropy=-1.0).backward()
    entropy = -log_prob
    assert log_alpha.grad.item() == pytest.approx(entropy - (-1.0))  # d loss / d log alpha
    opt = torch.optim.SGD([log_alpha], lr=0.1)
    opt.step()
    assert math.copysign(1, log_alpha.item()) == direction


def test_alpha_loss_does_not_reach_the_policy():
    log_prob = torch.full((4,), 1.0, requires_grad=True)
    alpha_loss(torch.zeros((), requires_grad=True), log_prob, -1.0).backward()
    assert log_prob.grad is None


def test_td_target_bootstraps_unless_terminated():
    reward = torch.tensor([1.0, 1.0])
    out = td_target(reward, torch.tensor([True, False]), torch.tensor([5.0, 5.0]), 0.9)
    assert out.tolist() == [1.0, 5.5]
