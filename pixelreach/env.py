"""PixelReach-v0: the Udacity arm as a Gymnasium env, observed through its 64x64 side camera."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np

from pixelreach.camera import CameraSpec, gl_list, projection_matrix, to_rgb_uint8, view_matrix
from pixelreach.objective import OBJECTIVES, WIN_LINKS, classify
from pixelreach.rewards import REWARDS, TABLE1, Reward
from pixelreach.sim import CONTROLS, BulletSim, TubeSpec, World, box_distance
from pixelreach.sim import position_targets, velocity_targets

STEP_SECONDS = 0.1  # one agent step = one frame of the original's 10 Hz camera


class PixelReachEnv(gym.Env):
    """Touch the tube from pixels. Discrete(2*dof) actions: a moves joint a//2, even +, odd -."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(
        self,
        objective: str = "arm",
        reward: str = "report",
        control: str = "position",
        dof: int = 2,
        max_steps: int = 100,
        render_mode: str | None = None,
        camera: CameraSpec | dict | None = None,
        renderer: str = "tiny",
        render_size: int = 256,
        substeps: int = 4,
        joint_delta: float = 0.15,
        velocity_delta: float = 0.1,
        velocity_max: float = 0.2,
        ground_z: float = 0.05,
        win_links: tuple[str, ...] | None = None,
        wrong_contact: str = "loss",
        target_x: float = 1.15,
        target_randomize: bool = False,
        target_x_range: tuple[float, float] = (0.9, 1.3),
        reward_k: float = 10.0,
        reward_alpha: float | None = None,
        reward_epsilon: float | None = None,
        reward_alpha1: float | None = None,
        reward_beta: float | None = None,
        gamma: float = 0.9,
    ):
        _check_choice("objective", objective, OBJECTIVES)
        _check_choice("reward", reward, REWARDS)
        _check_choice("control", control, CONTROLS)
        _check_choice("wrong_contact", wrong_contact, ("loss", "ignore"))
        _check_choice("render_mode", render_mode, (None, *self.metadata["render_modes"]))
        for name, value in (("max_steps", max_steps), ("substeps", substeps),
                            ("render_size", render_size)):
            if not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}")
        for name, value in (("joint_delta", joint_delta), ("velocity_delta", velocity_delta),
                            ("velocity_max", velocity_max)):
            if not value > 0:
                raise ValueError(f"{name} must be > 0, got {value!r}")
        lo, hi = target_x_range
        if not 0.0 < lo <= hi:
            raise ValueError(f"target_x_range must be 0 < low <= high, got {target_x_range!r}")

        self.objective, self.control, self.max_steps = objective, control, int(max_steps)
        self.render_mode = render_mode
        self.substeps, self.joint_delta = int(substeps), joint_delta
        self.velocity_delta, self.velocity_max = velocity_delta, velocity_max
        self.target_x, self.target_randomize, self.target_x_range = target_x, target_randomize, (lo, hi)
        self.win_links = frozenset(win_links if win_links is not None else WIN_LINKS[objective])
        self.wrong_contact = wrong_contact

        if camera is None:
            camera = CameraSpec()
        elif isinstance(camera, dict):
            camera = CameraSpec(**{k: tuple(v) if isinstance(v, list) else v for k, v in camera.items()})
        self.camera = camera
        self._view = gl_list(view_matrix(camera))
        self._proj = gl_list(projection_matrix(camera))
        big = replace(camera, width=render_size, height=render_size)
        self._big = (big, gl_list(projection_matrix(big)))

        table = TABLE1[objective]
        self.reward_fn = Reward(
            mode=reward, k=reward_k, max_steps=self.max_steps, gamma=gamma,
            alpha=table["alpha"] if reward_alpha is None else reward_alpha,
            epsilon=table["epsilon"] if reward_epsilon is None else reward_epsilon,
            alpha1=table["alpha1"] if reward_alpha1 is None else reward_alpha1,
            beta=table["beta"] if reward_beta is None else reward_beta,
        )

        self.sim = BulletSim(gui=render_mode == "human", renderer=renderer)
        self.world = World(self.sim, dof=dof, tube=TubeSpec(x=target_x), ground_z=ground_z)
        unknown = self.win_links - set(self.world.arm.link_index)
        if unknown:
            raise ValueError(f"win_links names unknown arm links: {sorted(unknown)}")
        self.arm = self.world.arm
        self.n_joints = len(self.arm.joints)
        self.action_space = gym.spaces.Discrete(2 * self.n_joints)
        self.observation_space = gym.spaces.Box(0, 255, (camera.height, camera.width, 3), np.uint8)
        self._targets = self.arm.rest_angles
        self._velocity = np.zeros(self.n_joints)
        self._step = 0
        self._tip = self.arm.tip()

    # -- Gymnasium API --------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        x = options.get("target_x")
        if x is None:
            x = self.np_random.uniform(*self.target_x_range) if self.target_randomize else self.target_x
        self.world.place_tube(x)
        self.arm.reset(options.get("angles"))
        self._targets = self.arm.angles.copy()
        self._velocity = np.zeros(self.n_joints)
        self._step = 0
        frame = self.arm.middle_frame()
        self._tip = self.arm.tip(frame)
        distance = self._distance(frame)
        self.reward_fn.reset(distance)
        return self._observe(), self._info(None, distance, 0.0, {})

    def step(self, action):
        action = int(action)
        if self.control == "position":
            self._targets = position_targets(self._targets, action, self.arm.lower, self.arm.upper,
                                             self.joint_delta)
            targets = self._targets
        else:
            targets, self._velocity = velocity_targets(
                self.arm.angles, self._velocity, action, self.arm.lower, self.arm.upper,
                self.velocity_delta, self.velocity_max)
        touch = self.world.move(targets, self.substeps, self._stop_links())
        self._step += 1

        frame = self.arm.middle_frame()
        tip = self.arm.tip(frame)
        speed = float(np.linalg.norm(tip - self._tip)) / STEP_SECONDS
        self._tip = tip
        distance = self._distance(frame)

        outcome = classify(touch.links & self._stop_links(), self.win_links)
        if outcome is None and touch.grounded:
            outcome = "ground"
        terminated = outcome is not None
        if not terminated and self._step >= self.max_steps:
            outcome = "timeout"
        reward, terms = self.reward_fn(outcome, distance, self._step)
        truncated = outcome == "timeout"
        return self._observe(), reward, terminated, truncated, self._info(outcome, distance, speed, terms)

    def render(self):
        if self.render_mode == "rgb_array":
            spec, proj = self._big
            raw = self.sim.render(spec.width, spec.height, self._view, proj)
            return to_rgb_uint8(raw, spec.width, spec.height)
        return None

    def close(self):
        self.sim.close()

    # -- exact resume ---------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        """Everything that evolves within an episode (the motion is kinematic, so this is all)."""
        return {
            "angles": self.arm.angles.copy(), "targets": self._targets.copy(),
            "velocity": self._velocity.copy(), "step": self._step, "tip": self._tip.copy(),
            "tube_x": self.world.tube_x, "reward": dict(vars(self.reward_fn)),
            "np_random": self.np_random.bit_generator.state,
        }

    def set_state(self, state: dict[str, Any]) -> np.ndarray:
        """Restore ``get_state``'s snapshot; returns the frame seen in that state."""
        self.world.place_tube(state["tube_x"])
        self.arm.set_angles(state["angles"])
        self._targets = np.array(state["targets"])
        self._velocity = np.array(state["velocity"])
        self._step, self._tip = int(state["step"]), np.array(state["tip"])
        vars(self.reward_fn).update(state["reward"])
        self.np_random.bit_generator.state = state["np_random"]
        return self._observe()

    # -- helpers --------------------------------------------------------------------------------
    def _stop_links(self) -> frozenset[str]:
        if self.wrong_contact == "ignore":
            return self.win_links
        return frozenset(self.arm.link_index) - {"world"}

    def _distance(self, frame) -> float:
        return box_distance(self.arm.middle_aabb(frame), self.world.tube_aabb())

    def _observe(self) -> np.ndarray:
        raw = self.sim.render(self.camera.width, self.camera.height, self._view, self._proj)
        return to_rgb_uint8(raw, self.camera.width, self.camera.height)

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


def _check_choice(name: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"{name} must be one of {tuple(choices)}, got {value!r}")
