"""PixelReach-v0: the Udacity arm as a Gymnasium env, observed through its 64x64 side camera.

The env only wires its parts: the world (pixelreach.sim), an actuator for the control mode
(actuation.py), the task (task.py, point_reach.py) and an observation (observation.py). Besides
the original's discrete position/velocity control from pixels it offers the course page's MDP:
``control="torque"`` (a Box of joint torques, real dynamics), ``obs="state"`` and
``task="point"``. ``sim_gap`` runs a perturbed "real" arm and ``domain_randomization`` draws one
per episode (simgap.py).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from pixelreach.env import actuation, point_reach, simgap, task  # noqa: F401  (they register)
from pixelreach.env.config import STEP_SECONDS, EnvConfig
from pixelreach.env.observation import Camera, Pixels, State, framed
from pixelreach.env.registry import CONTROLS, TASKS
from pixelreach.sim import BulletSim, TubeSpec, World

__all__ = ["PixelReachEnv", "STEP_SECONDS"]


class PixelReachEnv(gym.Env):
    """Touch the tube (or, task="point", reach a goal). Keyword arguments are EnvConfig's
    fields (pixelreach.env.config), each documented there with its unit; pixels and
    Discrete(2*dof) actions by default (a moves joint a//2, even +, odd -).

    info, every task: outcome, distance (m: the gripper's box to the tube's, or the tip to the
    goal), tip_pos (m), tip_speed (m/s), step, reward_terms (summing to the reward), angles
    (rad), joint_limit_hits (controlled joints at or past a limit during the step) and target
    (xyz m); the tube adds target_x and avg_delta, the point task goal (xyz m). For a curriculum
    and held-out evaluation: set_difficulty(level) and evaluation_placements(n, seed), whose
    dicts reset(options=...) takes as they are."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode={render_mode!r} must be None, rgb_array or human")
        self.cfg = cfg = EnvConfig(**kwargs).validate()
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": 1.0 / cfg.step_seconds}
        actuator = CONTROLS[cfg.control]
        timestep = actuator.sim_timestep(cfg)
        sim_kw = {} if timestep is None else {"timestep": timestep}
        self.sim = BulletSim(gui=render_mode == "human", renderer=cfg.renderer, **sim_kw)
        task_cls = TASKS[cfg.task]
        tube = TubeSpec(x=cfg.target_x) if task_cls.uses_tube else None
        self.world = World(
            self.sim, cfg.dof, tube, cfg.ground_z, base_limit=cfg.base_limit, robot=cfg.robot
        )
        self.arm = self.world.arm
        self.task = task_cls(self.world, cfg)
        self.actuator = actuator(self.world, cfg, self.task.stop_links, self.task.stop_on_ground)
        mount = self.task.reach_point  # where a gripper-mounted camera sits
        robot = self.arm.robot
        self.camera = Camera(self.sim, framed(cfg.camera, robot), cfg.render_size, mount)
        self.camera2 = None
        if cfg.camera2 is not None:
            self.camera2 = Camera(self.sim, framed(cfg.camera2, robot), cfg.render_size, mount)
        if cfg.obs == "state":
            offset = self.task.reach_point if cfg.state_offset else None
            self.observe = State(self.world, self.task.target, offset)
        else:
            self.observe = Pixels(self.camera, lambda: self.np_random, self.camera2)
        self.action_space = self.actuator.action_space
        self.observation_space = self.observe.space
        self._init_gap(cfg.sim_gap)
        self._step, self._tip = 0, self.arm.tip()

    # -- Gymnasium API --------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        self.task.check_placement(options)  # an unread key or a NaN is refused, not played
        self.task.place(self.np_random, options)
        if self.cfg.domain_randomization:
            self._set_gap(simgap.sample(self._gap_radius, self.np_random))
        self.arm.reset(options.get("angles"))
        self.actuator.reset()
        self._step = 0
        self._tip = self.arm.tip()
        distance = self.task.begin()
        return self.observe(), self._info(None, distance, 0.0, {}, self.arm.limit_hits())

    def step(self, action):
        self.task.advance()
        touch = self.actuator.step(action)
        self._step += 1
        tip, previous = self.arm.tip(), self._tip
        moved = tip - previous  # np.linalg.norm's own arithmetic, without its overhead
        self._tip, speed = tip, math.sqrt(moved.dot(moved)) / self.cfg.step_seconds
        distance = self.task.distance()
        outcome = self.task.outcome(touch, self._step, distance)
        effort = self.actuator.effort
        reward, terms = self.task.reward(outcome, distance, self._step, effort, touch)
        terminated = outcome in self.task.terminal
        truncated = not terminated and self._step >= self.cfg.max_steps
        info = self._info(outcome, distance, speed, terms, touch.limits)
        return self.observe(), reward, terminated, truncated, info

    def render(self):
        return self.camera.view_frame() if self.render_mode == "rgb_array" else None

    def close(self):
        self.sim.close()

    def set_max_steps(self, steps: int) -> None:
        """A new timeout (gymnasium.make's max_episode_steps): outcome and win reward follow."""
        self.cfg.max_steps = self.task.reward_fn.max_steps = steps
        self.cfg.validate()

    # -- views of the parts -----------------------------------------------------------------------
    objective = property(lambda self: self.cfg.objective)
    control = property(lambda self: self.cfg.control)
    max_steps = property(lambda self: self.cfg.max_steps)
    n_joints = property(lambda self: self.actuator.n_joints)
    win_links = property(lambda self: self.task.win_links)
    reward_fn = property(lambda self: self.task.reward_fn)

    @property
    def gap(self) -> simgap.SimGap:
        """The perturbation in force (the nominal arm when clean)."""
        return self.actuator.gap

    # -- placements and curriculum (the task's; here for wrappers' env.call) ---------------------
    def evaluation_placements(
        self, n: int, seed: int = 0, level: float = 1.0
    ) -> list[dict[str, Any]]:
        """``n`` reset-options dicts spanning the task's range (Task.evaluation_placements)."""
        return self.task.evaluation_placements(n, seed, level)

    def set_difficulty(self, level: float) -> None:
        """Scale the drawn placement ranges to ``level`` in [0, 1] from the next reset on."""
        self.task.set_difficulty(level)

    # -- exact resume ---------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """Everything that evolves within an episode, as plain data (lists, numbers, strings)."""
        gap = self.actuator.gap
        return {
            "angles": self.arm.angles.tolist(),
            "joint_velocities": self.arm.velocities.tolist(),
            "step": self._step,
            "tip": self._tip.tolist(),
            "np_random": self.np_random.bit_generator.state,
            "gap": None if gap == simgap.NOMINAL else gap.to_dict(),
            "actuator": self.actuator.get_state(),
            "task": self.task.get_state(),
        }

    def set_state(self, state: dict[str, Any]) -> np.ndarray:
        """Restore ``get_state``'s snapshot; returns the observation seen in that state."""
        self.task.set_state(state["task"])
        gap = state["gap"]
        self._set_gap(simgap.NOMINAL if gap is None else simgap.SimGap.from_dict(gap))
        self.actuator.set_state(state["actuator"])
        if self.actuator.dynamic:  # the physics carries the velocities on
            self.arm.set_state(state["angles"], state["joint_velocities"])
        else:  # kinematic: the joints rest, the observation remembers the last step's motion
            self.arm.set_angles(state["angles"])
            self.arm.velocities = np.array(state["joint_velocities"], dtype=np.float64)
        self._step, self._tip = int(state["step"]), np.array(state["tip"])
        self.np_random.bit_generator.state = state["np_random"]
        return self.observe()

    # -- the sim gap ----------------------------------------------------------------------------
    def _init_gap(self, sim_gap) -> None:
        if isinstance(sim_gap, simgap.SimGap):  # a hand-made arm (tests, notebooks)
            self.sim_gap, spec = "custom", sim_gap
        else:
            self.sim_gap, spec = sim_gap, simgap.PRESETS[sim_gap or simgap.DEFAULT]
        self._gap_radius = spec  # what domain randomization draws within
        if self.sim_gap is not None and not self.cfg.domain_randomization:
            self._set_gap(spec)

    def _set_gap(self, gap: simgap.SimGap) -> None:
        """Put ``gap`` in force on the actuator (error, latency, masses) and the cameras."""
        self.actuator.set_gap(gap)
        self.camera.set_gap(gap)
        if self.camera2 is not None:  # the same jitter moves both
            self.camera2.set_gap(gap)
        self.observe.set_gap(gap)

    def _info(self, outcome, distance, speed, terms, limit_hits) -> dict[str, Any]:
        return {
            "outcome": outcome,
            "distance": distance,
            "tip_pos": self._tip.copy(),
            "tip_speed": speed,
            "step": self._step,
            "reward_terms": terms,
            "angles": self.arm.angles.copy(),
            "joint_limit_hits": limit_hits,
            **self.task.info(),
        }
