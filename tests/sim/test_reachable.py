"""Every place a robot's defaults put the tube or a goal can be reached: a search over the
joints' ranges finds a pose that touches the tube with the end effector alone (no other link
touching, the probe above the ground), or that puts the tip on the goal. The ends of the
tube's reach, beyond which the config refuses a tube, are touched by some arm link."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pixelreach.env import workspace
from pixelreach.sim import ROBOTS, BulletSim, TubeSpec, World
from pixelreach.sim.client import pybullet

SHIPPED = ("udacity", "udacity4", "iiwa")


def search(arm, cost, rng, tries: int = 6, steps: int = 400) -> tuple[float, np.ndarray]:
    """The lowest ``cost(angles)`` a random-restart hill climb within the joint limits finds."""
    best, best_q = math.inf, arm.rest_angles
    for t in range(tries):
        q = arm.rest_angles if t == 0 else rng.uniform(arm.lower, arm.upper)
        value, scale = cost(q), 0.5
        for _ in range(steps):
            trial = np.clip(q + rng.normal(0.0, scale, q.shape), arm.lower, arm.upper)
            trial_value = cost(trial)
            if trial_value < value:
                q, value = trial, trial_value
            else:
                scale = max(0.02, scale * 0.99)
        if value < best:
            best, best_q = value, q
    return best, best_q


def touch_cost(world, effectors: set[int]):
    """0 when ``effectors`` alone touch the tube, the probe clear of the ground."""
    sim, arm = world.sim, world.arm

    def cost(q):
        arm.set_angles(q)
        points = sim.call(pybullet.getClosestPoints, world.tube, arm.body, 5.0)
        near = [(p[4], p[8]) for p in points]
        gap = min(d for link, d in near if link in effectors)
        others = sum(max(0.0, 0.01 - d) for link, d in near if link not in effectors)
        grounded = max(0.0, world.ground_z + 0.01 - arm.middle_aabb()[0, 2])
        return max(gap, 0.0) + 10 * others + 10 * grounded

    return cost


def default_places(robot) -> list[tuple[float, float]]:
    """(x, y) of the tube: the defaults' line and, with a turning base, the annulus's radii."""
    ws = robot.workspace
    places = [(x, 0.0) for x in sorted({ws["target_x"], *ws["target_x_range"]})]
    if any(robot.base_joint in joints for joints in robot.controlled.values()):
        for radius in ws["target_radius_range"]:
            places.append((radius * math.cos(0.7), radius * math.sin(0.7)))  # turned 0.7 rad
    return places


def touchable(name: str, places, by_gripper: bool) -> None:
    robot = ROBOTS[name]
    sim = BulletSim()
    world = World(sim, max(robot.controlled), TubeSpec(), robot=name)
    arm = world.arm
    names = {robot.end_effector} if by_gripper else set(robot.links)
    effectors = {arm.link_index[link] for link in names}
    rng = np.random.default_rng(0)
    for x, y in places:
        world.place_tube(x, y)
        value, q = search(arm, touch_cost(world, effectors), rng)
        arm.set_angles(q)
        touch = world.touch()
        assert value < 1e-3 and touch.links and touch.links <= names, (x, y, value, touch)
        assert not touch.grounded
    sim.close()


@pytest.mark.parametrize("name", SHIPPED)
def test_every_default_tube_place_is_touchable_by_the_gripper_alone(name):
    touchable(name, default_places(ROBOTS[name]), by_gripper=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
def test_the_ends_of_the_tubes_reach_are_touchable_by_the_arm(name):
    touchable(name, [(x, 0.0) for x in ROBOTS[name].tube_reach], by_gripper=False)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_corner_of_the_default_goal_region_is_reachable_by_the_tip(name):
    robot = ROBOTS[name]
    sim = BulletSim()
    world = World(sim, max(robot.controlled), None, robot=name)
    arm = world.arm
    rng = np.random.default_rng(0)
    ws = robot.workspace
    for rho in ws["goal_radius_range"]:
        for phi in ws["goal_angle_range"]:
            x, z = workspace.to_xz(robot.reach, rho, phi)
            goal = np.array([x, 0.0, z])

            def cost(q, goal=goal):
                arm.set_angles(q)
                grounded = max(0.0, world.ground_z + 0.01 - arm.middle_aabb()[0, 2])
                return float(np.linalg.norm(arm.tip() - goal)) + 10 * grounded

            value, _ = search(arm, cost, rng)
            assert value < 0.01, (rho, phi, value)  # within a fifth of the default tolerance
    sim.close()
