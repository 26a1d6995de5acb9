"""The sim gap: each perturbation changes what it should, and nothing changes without one."""

from dataclasses import replace

import numpy as np
import pytest

from pixelreach.env import PixelReachEnv, simgap
from pixelreach.env.config import EnvConfig
from pixelreach.env.simgap import NOMINAL, PRESETS, SimGap


def pose(*angles):
    return {"angles": np.array(angles, dtype=float)}


# -- presets ------------------------------------------------------------------------------------
def test_resolve_maps_booleans_and_names():
    assert simgap.resolve(False) is None and simgap.resolve(None) is None
    assert simgap.resolve("false") is None
    assert simgap.resolve(True) == simgap.resolve("True") == simgap.resolve("real") == "default"
    assert simgap.resolve("harsh") == "harsh"
    assert PRESETS["none"] == NOMINAL


@pytest.mark.parametrize(
    "make",
    [
        lambda: simgap.resolve("bogus"),
        lambda: PixelReachEnv(sim_gap="bogus"),
    ],
)
def test_bad_preset_names_it_and_lists_the_presets(make):
    with pytest.raises(ValueError, match="'bogus'.*none, mild, default, harsh"):
        make()


def test_bad_preset_in_the_config_names_the_key():
    with pytest.raises(ValueError, match=r"env.sim_gap='bogus' must be one of none, mild"):
        EnvConfig(sim_gap="bogus").validate("env.")
    assert EnvConfig(sim_gap="True").validate().sim_gap == "default"


def test_presets_grow_from_mild_to_harsh():
    mild, default, harsh = (PRESETS[n] for n in ("mild", "default", "harsh"))
    for field in ("offset", "fov_shift", "pixel_noise", "mass_scale", "friction"):
        assert getattr(mild, field) < getattr(default, field) < getattr(harsh, field), field
    assert mild.gain > default.gain > harsh.gain
    assert mild.latency <= default.latency < harsh.latency


def test_sample_stays_within_the_preset_and_uses_the_rng():
    radius = PRESETS["default"]
    draws = [simgap.sample(radius, np.random.default_rng(s)) for s in range(50)]
    for g in draws:
        assert abs(g.gain - 1.0) <= 1.0 - radius.gain
        assert 0.0 <= g.friction <= radius.friction and 0 <= g.latency <= radius.latency
        assert np.all(np.abs(g.eye_shift) <= np.abs(radius.eye_shift))
    assert len({g.gain for g in draws}) == 50
    assert {g.latency for g in draws} == {0, 1}
    assert simgap.sample(radius, np.random.default_rng(3)) == draws[3]


# -- the clean env is untouched -----------------------------------------------------------------
def test_none_preset_is_the_clean_env(make_env, helpers):
    clean, none = make_env(), make_env(sim_gap="none")
    assert none.gap == NOMINAL and none.observe.gap is None  # the clean fast path
    a, b = helpers.rollout(clean, 0, 30), helpers.rollout(none, 0, 30)
    for x, y in zip(a[0], b[0], strict=True):
        np.testing.assert_array_equal(x, y)
    assert a[1] == b[1]


# -- each perturbation --------------------------------------------------------------------------
def test_camera_jitter_changes_the_frame_and_nothing_else(make_env):
    clean = make_env()
    moved = make_env(sim_gap=SimGap(eye_shift=(0.1, 0.0, 0.1)))
    wider = make_env(sim_gap=SimGap(fov_shift=5.0))
    frames = [env.reset(seed=0, options=pose(0.9, 0.6)) for env in (clean, moved, wider)]
    (f0, i0), (f1, i1), (f2, _) = frames
    assert np.mean(f0 != f1) > 0.01 and np.mean(f0 != f2) > 0.01
    np.testing.assert_array_equal(i0["tip_pos"], i1["tip_pos"])  # the arm did not move
    again, _ = moved.reset(seed=5, options=pose(0.9, 0.6))
    np.testing.assert_array_equal(f1, again)  # a moved camera is not noise


def test_colour_gain_and_pixel_noise(make_env):
    clean, _ = make_env().reset(seed=0)
    tinted = make_env(sim_gap=SimGap(color_gain=(1.0, 1.0, 0.5)))
    frame, _ = tinted.reset(seed=0)
    blue = clean[..., 2].astype(float)
    np.testing.assert_allclose(frame[..., 2], np.rint(blue * 0.5), atol=1)
    np.testing.assert_array_equal(frame[..., :2], clean[..., :2])
    noisy = make_env(sim_gap=SimGap(pixel_noise=8.0))
    a, _ = noisy.reset(seed=0)
    b, _ = noisy.reset(seed=1)  # same state, fresh noise
    diff = a.astype(float) - b
    assert np.mean(a != b) > 0.5
    assert np.std(diff) == pytest.approx(8.0 * np.sqrt(2), rel=0.2)  # clipping trims a little


def test_latency_delays_the_joint_by_one_step(make_env):
    clean, late = make_env(), make_env(sim_gap=SimGap(latency=1))
    clean.reset(seed=0)
    late.reset(seed=0)
    actions = [0, 0, 2, 1]
    path = [clean.step(a)[4]["angles"] for a in actions]
    delayed = [late.step(a)[4]["angles"] for a in actions]
    np.testing.assert_allclose(delayed[0], [0.0, 0.25])  # the first action is still in flight
    for k in range(1, len(actions)):
        np.testing.assert_allclose(delayed[k], path[k - 1])
    late.reset(seed=0)  # a reset empties the queue
    np.testing.assert_allclose(late.step(2)[4]["angles"], [0.0, 0.25])


@pytest.mark.parametrize("control", ["position", "velocity"])
def test_gain_and_offset_scale_the_increment(make_env, control):
    delta = 0.15 if control == "position" else 0.1
    env = make_env(control=control, sim_gap=SimGap(gain=0.5))
    env.reset(seed=0)
    np.testing.assert_allclose(env.step(0)[4]["angles"], [0.5 * delta, 0.25])
    biased = make_env(control=control, sim_gap=SimGap(offset=0.2))
    biased.reset(seed=0)
    up = biased.step(2)[4]["angles"][1] - 0.25
    assert up == pytest.approx(1.2 * delta)
    if control == "position":  # a down step is short by the same bias
        assert biased.step(3)[4]["angles"][1] - 0.25 - up == pytest.approx(-0.8 * delta)


def torque_response(env, action, steps=3, start=(0.5, 0.5)) -> float:
    env.reset(seed=0, options=pose(*start))
    for _ in range(steps):
        _, _, terminated, _, info = env.step(np.array(action, dtype=np.float32))
        assert not terminated
    return float(info["angles"][0] - start[0])


def test_mass_changes_the_torque_response(make_env):
    kw = {"control": "torque", "obs": "state"}
    heavier = SimGap(mass_scale=2.0)
    # straight up, where gravity has no lever yet: twice the mass and inertia, half the motion
    light = torque_response(make_env(**kw), [0.3, 0.0], steps=1, start=(0.0, 0.0))
    heavy = torque_response(make_env(**kw, sim_gap=heavier), [0.3, 0.0], steps=1, start=(0.0, 0.0))
    assert light > 0.01
    assert heavy == pytest.approx(light / 2, rel=0.05)
    # tilted: the compensation, sized for the nominal arm, holds it but lets the heavy one sag
    assert abs(torque_response(make_env(**kw), [0.0, 0.0])) < 1e-4
    assert torque_response(make_env(**kw, sim_gap=heavier), [0.0, 0.0]) > 0.05


def test_friction_holds_against_small_torques(make_env):
    kw = {"control": "torque", "obs": "state"}
    assert torque_response(make_env(**kw), [0.1, 0.0]) > 0.01  # 2 N·m moves the free arm
    stuck = torque_response(make_env(**kw, sim_gap=SimGap(friction=5.0)), [0.1, 0.0])
    assert abs(stuck) < 1e-3


def test_torque_gain_scales_the_response(make_env):
    kw = {"control": "torque", "obs": "state"}
    full = torque_response(make_env(**kw), [0.3, 0.0], steps=1)
    half = torque_response(make_env(**kw, sim_gap=SimGap(gain=0.5)), [0.3, 0.0], steps=1)
    assert half == pytest.approx(full / 2, rel=0.05)  # from rest: displacement ~ torque


# -- domain randomization -----------------------------------------------------------------------
def test_domain_randomization_draws_an_arm_per_episode(make_env):
    env = make_env(domain_randomization=True)
    assert env.sim_gap is None  # draws within the default preset
    env.reset(seed=0)
    first = env.gap
    env.reset()
    second = env.gap
    env.reset(seed=0)
    assert env.gap == first != second
    assert abs(first.gain - 1.0) <= 1.0 - PRESETS["default"].gain
    harsh = make_env(domain_randomization=True, sim_gap="harsh", control="torque", obs="state")
    harsh.reset(seed=1)
    assert harsh.arm.mass_scale == harsh.gap.mass_scale != 1.0


def test_state_round_trip_keeps_the_gap_and_the_queue(make_env):
    env = make_env(domain_randomization=True, sim_gap=replace(PRESETS["harsh"], pixel_noise=0.0))
    env.reset(seed=2)
    env.step(0)
    state = env.get_state()
    after = [env.step(a)[4]["angles"] for a in (2, 2, 1)]
    other = make_env(domain_randomization=True, sim_gap="mild")
    other.reset(seed=9)
    other.set_state(state)
    assert other.gap == env.gap
    for a, expected in zip((2, 2, 1), after, strict=True):
        np.testing.assert_allclose(other.step(a)[4]["angles"], expected)
