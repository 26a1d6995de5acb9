"""PixelReach-v0: the Udacity arm as a Gymnasium env, observed through its 64x64 side camera.

The env only wires its parts: the world (pixelreach.sim), an actuator for the control mode
(actuation.py), the task (task.py) and an observation (observation.py). Besides the original's
discrete position/velocity control from pixels it offers the course page's MDP:
``control="torque"`` (a Box of joint torques, real dynamics) and ``obs="state"``. ``sim_gap`` runs
a perturbed "real" arm and ``domain_randomization`` draws one per episode (simgap.py).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from pixelreach.env import simgap
from pixelreach.env.actuation import ACTUATORS, STEP_SECONDS
from pixelreach.env.config import EnvConfig
from pixelreach.env.observation import Camera, Pixels, State
from pixelreach.env.task import TubeTouch
from pixelreach.sim import BulletSim, TubeSpec, World

__all__ = ["PixelReachEnv", "STEP_SECONDS"]


class PixelReachEnv(gym.Env):
    """Touch the tube. Keyword arguments are EnvConfig's fields (pixelreach.env.config), each
    documented there with its unit; pixels and Discrete(2*dof) actions by default (a moves
    joint a//2, even +, odd -)."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode={render_mode!r} must be None, rgb_array or human")
        self.cfg = cfg = EnvConfig(**kwargs).validate()
        self.render_mode = render_mode
        sim_kw = {"timestep": STEP_SECONDS / cfg.torque_substeps} if cfg.control == "torque" else {}
        self.sim = BulletSim(gui=render_mode == "human", renderer=cfg.renderer, **sim_kw)
        self.world = World(self.sim, cfg.dof, TubeSpec(x=cfg.target_x), cfg.ground_z)
        self.arm = self.world.arm
        self.task = TubeTouch(self.world, cfg)
        self.actuator = ACTUATORS[cfg.control](self.world, cfg, self.task.stop_links)
        self.camera = Camera(self.sim, cfg.camera, cfg.render_size)
        if cfg.obs == "state":
            self.observe = State(self.world, self.task.target)
        else:
            self.observe = Pixels(self.camera, lambda: self.np_random)
        self.action_space = self.actuator.action_space
        self.observation_space = self.observe.space
        self._init_gap(cfg.sim_gap)
        self._step, self._tip = 0, self.arm.tip()

    # -- Gymnasium API --------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        self.task.place(self.np_random, options)
        if self.cfg.domain_randomization:
            self._set_gap(simgap.sample(self._gap_radius, self.np_random))
        self.arm.reset(options.get("angles"))
        self.actuator.reset()
        self._step = 0
        frame = self.arm.middle_frame()
        self._tip = self.arm.tip(frame)
        distance = self.task.begin(frame)
        return self.observe(), self._info(None, distance, 0.0, {})

    def step(self, action):
        touch = self.actuator.step(action)
        self._step += 1
        frame = self.arm.middle_frame()
        tip, previous = self.arm.tip(frame), self._tip
        self._tip, speed = tip, float(np.linalg.norm(tip - previous)) / STEP_SECONDS
        distance, outcome = self.task.distance(frame), self.task.outcome(touch, self._step)
        reward, terms = self.task.reward(outcome, distance, self._step)
        info = self._info(outcome, distance, speed, terms)
        return self.observe(), reward, outcome in TERMINAL, outcome == "timeout", info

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
        if self.cfg.control == "torque":  # the physics carries the velocities on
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
        """Put ``gap`` in force on the actuator (error, latency, masses) and the camera."""
        self.actuator.set_gap(gap)
        self.camera.set_gap(gap)
        self.observe.set_gap(gap)

    def _info(self, outcome, distance, speed, terms) -> dict[str, Any]:
        return {
            "outcome": outcome,
            "distance": distance,
            "tip_pos": self._tip.copy(),
            "tip_speed": speed,
            "step": self._step,
            "reward_terms": terms,
            "avg_delta": self.reward_fn.avg_delta,
            "angles": self.arm.angles.copy(),
            "target_x": self.world.tube_x,
        }


TERMINAL = frozenset({"win", "wrong_contact", "ground"})
