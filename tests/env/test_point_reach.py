"""task=point: the goal, its region and reachability, the outcomes, each reward recomputed from
info, the action penalty, joint-limit hits and step_seconds."""

import math

import numpy as np
import pytest

from pixelreach.env import workspace
from pixelreach.sim.robots.udacity import JOINT_RANGE, Udacity

POINT = {"task": "point", "reward": "sparse", "control": "torque", "obs": "state"}


def reach_with_pd(env, options, steps=60):
    """A joint-space PD controller onto the goal's inverse kinematics (gravity is compensated)."""
    obs, info = env.reset(seed=0, options=options)
    goal = info["goal"]
    target = np.array(workspace.inverse_kinematics(Udacity.reach, goal[0], goal[2]))
    for _ in range(steps):
        q, v = obs[:2], obs[2:4]
        action = np.clip(3.0 * (target - q) - 1.0 * v, -1, 1).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    return reward, terminated, truncated, info


def ik_pose(goal):
    return {"angles": np.array(workspace.inverse_kinematics(Udacity.reach, goal[0], goal[2]))}


def test_goal_is_in_the_state_and_in_the_info(make_env):
    env = make_env(**POINT)
    obs, info = env.reset(seed=3)
    assert len(info["goal"]) == 3 and info["goal"][1] == 0.0
    np.testing.assert_allclose(obs[-3:], info["goal"], atol=1e-6)
    np.testing.assert_allclose(env.sim.body_position(env.task.marker), info["goal"])
    assert info["distance"] == pytest.approx(np.linalg.norm(info["tip_pos"] - info["goal"]))
    assert "target_x" not in info and env.world.tube is None


def test_goals_lie_in_their_region_span_it_and_are_reachable(make_env):
    env = make_env(**POINT)
    polar = []
    for seed in range(200):
        goal = env.reset(seed=seed)[1]["goal"]
        rho = math.hypot(goal[0], goal[2] - 0.3)
        phi = math.atan2(goal[0], goal[2] - 0.3)
        polar.append((rho, phi))
        q = np.array(workspace.inverse_kinematics(Udacity.reach, goal[0], goal[2]))
        assert np.all(q >= JOINT_RANGE[0]) and np.all(q <= JOINT_RANGE[1]), (goal, q)
        env.arm.set_angles(q)  # forward kinematics through pybullet agrees
        np.testing.assert_allclose(env.arm.tip(), goal, atol=1e-6)
        assert goal[2] >= 0.05 + 0.05 + workspace.PROBE_CLEARANCE  # above the ground threshold
    rho, phi = np.array(polar).T
    assert rho.min() >= 0.9 - 1e-9 and rho.max() <= 1.45 + 1e-9
    assert phi.min() >= 0.3 - 1e-9 and phi.max() <= 1.5 + 1e-9
    assert rho.min() < 0.93 and rho.max() > 1.42 and phi.min() < 0.35 and phi.max() > 1.45


@pytest.mark.parametrize("placement", range(9))
def test_a_pd_controller_reaches_every_evaluation_goal(make_env, placement):
    env = make_env(**POINT)
    options = env.evaluation_placements(9)[placement]
    reward, terminated, truncated, info = reach_with_pd(env, options)
    assert (info["outcome"], terminated, truncated) == ("win", True, False)
    assert info["distance"] <= 0.05 and reward == 1.0
    r, a = options["goal_radius"], options["goal_angle"]
    np.testing.assert_allclose(info["goal"], [r * math.sin(a), 0.0, 0.3 + r * math.cos(a)])


def test_teleport_to_the_ik_pose_wins_in_one_step(make_env):
    env = make_env(**POINT)
    goal = env.reset(seed=5)[1]["goal"]
    _, info = env.reset(seed=5, options=ik_pose(goal))
    assert info["distance"] < 1e-6
    _, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
    assert (info["outcome"], reward, terminated, truncated) == ("win", 1.0, True, False)


def test_reach_ends_episode_false_runs_on_to_max_steps(make_env):
    env = make_env(**POINT, reach_ends_episode=False, max_steps=6)
    goal = env.reset(seed=5)[1]["goal"]
    env.reset(seed=5, options=ik_pose(goal))
    flags = []
    for _ in range(6):
        _, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        flags.append((info["outcome"], reward, terminated, truncated))
    assert flags[:-1] == [("win", 1.0, False, False)] * 5
    assert flags[-1] == ("win", 1.0, False, True)  # within the tolerance at the timeout


def test_timeout_and_the_ground_is_only_a_collision(make_env):
    env = make_env(**POINT, max_steps=3)
    env.reset(seed=0)
    outcomes = [env.step(np.zeros(2, np.float32))[4]["outcome"] for _ in range(3)]
    assert outcomes == [None, None, "timeout"]
    env = make_env(**POINT, max_steps=20)
    env.reset(seed=0, options={"angles": np.array([1.5, 0.8])})
    lowest = []
    for _ in range(20):  # slam forward onto the ground at full torque
        _, _, terminated, truncated, info = env.step(np.array([1.0, 1.0], np.float32))
        lowest.append(env.arm.middle_aabb()[0, 2])
        assert not terminated  # a ground contact would pay a -distance reward to crash
    assert min(lowest) <= 0.05  # it did reach the ground threshold
    assert truncated and info["outcome"] == "timeout"


# -- rewards, recomputed from info ---------------------------------------------------------------
def recompute(mode, info, prev_distance, terminated, gamma):
    d, win = info["distance"], 1.0 if info["outcome"] == "win" else 0.0
    if mode == "sparse":
        return win
    if mode == "shaped":
        return -d
    if mode == "misshaped":
        return 6 * (prev_distance - d)
    phi_next = 0.0 if terminated else -d  # potential
    return win + gamma * phi_next - (-prev_distance)


@pytest.mark.parametrize("mode", ["sparse", "shaped", "misshaped", "potential"])
@pytest.mark.parametrize("penalty", [0.0, 0.3])
def test_point_rewards_recomputed_by_hand(make_env, mode, penalty):
    env = make_env(**{**POINT, "reward": mode}, action_penalty=penalty, gamma=0.95)
    rng = np.random.default_rng(1)
    saw_win = False
    for episode in range(3):
        _, info = env.reset(seed=episode)
        if episode == 0:  # one episode that wins, for the win terms
            target = np.array(
                workspace.inverse_kinematics(Udacity.reach, info["goal"][0], info["goal"][2])
            )
        prev = info["distance"]
        for _ in range(40):
            q = env.arm.angles
            if episode == 0:
                action = np.clip(3.0 * (target - q) - env.arm.velocities, -1, 1)
            else:
                action = rng.uniform(-1.5, 1.5, 2)
            action = action.astype(np.float32)
            _, reward, terminated, truncated, info = env.step(action)
            terms = info["reward_terms"]
            expected = recompute(mode, info, prev, terminated, 0.95)
            effort = float(np.sum(np.clip(action.astype(np.float64), -1, 1) ** 2))
            if penalty:
                assert terms["action"] == pytest.approx(-penalty * effort)
                expected -= penalty * effort
            else:
                assert "action" not in terms
            assert reward == pytest.approx(expected, abs=1e-12)
            assert reward == pytest.approx(sum(terms.values()), abs=1e-12)
            saw_win |= info["outcome"] == "win"
            prev = info["distance"]
            if terminated or truncated:
                break
    assert saw_win


def test_report_reward_is_the_tubes():
    from pixelreach.env import PixelReachEnv

    with pytest.raises(
        ValueError, match=r"^reward='report' is not for task=point: it takes sparse"
    ) as err:
        PixelReachEnv(task="point")
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("control", ["position", "velocity"])
def test_action_penalty_on_discrete_actions_is_one_increment(make_env, control):
    env = make_env(control=control, action_penalty=0.25)
    env.reset(seed=0)
    _, reward, _, _, info = env.step(0)
    assert info["reward_terms"]["action"] == -0.25
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    plain = make_env(control=control)
    plain.reset(seed=0)
    _, plain_reward, _, _, plain_info = plain.step(0)
    assert reward == pytest.approx(plain_reward - 0.25)
    assert "action" not in plain_info["reward_terms"]


# -- joint limits -------------------------------------------------------------------------------
def test_joint_limit_hits_in_position_control(make_env):
    env = make_env()
    _, info = env.reset(seed=0, options={"angles": np.array([0.0, 1.85])})
    assert info["joint_limit_hits"] == 0
    assert env.step(2)[4]["joint_limit_hits"] == 1  # joint2 at 2.0
    assert env.step(2)[4]["joint_limit_hits"] == 1  # pushing on: still there
    assert env.step(3)[4]["joint_limit_hits"] == 0
    env.reset(seed=0, options={"angles": np.array([-0.6, 1.85])})
    env.step(1)
    assert env.step(2)[4]["joint_limit_hits"] == 2  # both at a limit


@pytest.mark.parametrize("max_torque", [20.0, 200.0])
@pytest.mark.parametrize("hard", [False, True])
def test_torque_arm_meets_its_limits(make_env, max_torque, hard):
    env = make_env(control="torque", obs="state", max_torque=max_torque, hard_joint_limits=hard)
    env.reset(seed=0, options={"angles": np.array([0.0, 1.0])})
    hits, top = [], 0.0
    for _ in range(15):
        _, _, terminated, _, info = env.step(np.array([0.0, 1.0], np.float32))
        top = max(top, env.arm.read_angles()[0][1])
        hits.append(info["joint_limit_hits"])
        assert not terminated
    if hard:
        assert top <= 2.0 + 1e-12  # never past the end stop
    else:  # pybullet's own limit constraint: it holds, after a small overshoot
        assert 2.0 < top < 2.06
    assert info["angles"][1] == pytest.approx(2.0, abs=1e-6)
    # joint1, swung by the reaction, may have met its own stop too: hits count what is there
    lower, upper = np.array(JOINT_RANGE)
    at = np.isclose(info["angles"], lower, atol=1e-6) | np.isclose(info["angles"], upper, atol=1e-6)
    assert hits[0] == 0 and hits[-1] == at.sum() >= 1
    env.reset(seed=0, options={"angles": np.array([0.0, 1.9])})
    _, _, _, _, info = env.step(np.array([0.0, -1.0], np.float32))  # pulled away from it
    assert info["angles"][1] < 1.9 and info["joint_limit_hits"] == 0


# -- step_seconds -------------------------------------------------------------------------------
def test_step_seconds_sets_speeds_physics_and_fps(make_env):
    env = make_env(obs="state", step_seconds=0.05)
    _, info0 = env.reset(seed=0)
    obs, *_, info1 = env.step(0)
    assert obs[2] == pytest.approx(0.15 / 0.05)  # joint1's kinematic velocity, rad/s
    moved = np.linalg.norm(info1["tip_pos"] - info0["tip_pos"])
    assert info1["tip_speed"] == pytest.approx(moved / 0.05)
    assert env.metadata["render_fps"] == pytest.approx(20.0)
    torque = make_env(control="torque", step_seconds=0.05, torque_substeps=6)
    assert torque.sim.timestep == pytest.approx(0.05 / 6)
    assert make_env(control="torque").sim.timestep == pytest.approx(0.1 / 12)


def goal_pixels(env) -> list[np.ndarray]:
    """For each evaluation placement, where the frame changes when only the goal moves away,
    after checking that those pixels are the goal's green (not an arm part or the ground)."""
    from docsgen.tube_pixels import goal_mask

    masks = []
    for i, placement in enumerate(env.evaluation_placements(25, seed=2026)):
        env.reset(seed=i, options=placement)
        goal = env.task.goal.copy()
        frame, changed = goal_mask(env)
        np.testing.assert_array_equal(env.task.goal, goal)  # put back
        np.testing.assert_array_equal(env.camera.frame(), frame)
        r, g, b = (frame[changed][:, k].astype(int) for k in range(3))
        assert np.all((g > r) & (g > b)), placement
        masks.append(changed)
    return masks


def test_the_goal_shows_in_the_64x64_frame_wherever_it_is_placed(make_env):
    """A policy from pixels needs the goal in the frame. With the report's camera and a sphere
    of the tolerance's radius it covers 1-4 pixels: seen, but barely."""
    env = make_env(task="point", control="torque", reward="shaped")
    assert all(mask.sum() >= 1 for mask in goal_pixels(env))


@pytest.mark.slow
def test_the_pixel_presets_goal_is_a_few_pixels_wide_in_every_placement(make_env):
    """+experiment=reach_sac_pixels draws a larger sphere and frames the arm's reach: at least
    4 pixels across and 12 in all, in each held-out placement."""
    from pixelreach.cli.checks import config_of
    from pixelreach.training.config import env_kwargs

    kwargs = env_kwargs(config_of(["+experiment=reach_sac_pixels"]))
    env = make_env(**kwargs)
    for mask in goal_pixels(env):
        assert mask.sum(axis=1).max() >= 4 and mask.sum() >= 12
