"""PixelReach-v0: the Udacity arm as a Gymnasium env, observed through its 64x64 side camera.

Besides the original's discrete position/velocity control from pixels, the lesson's MDP (seed
000): ``control="torque"`` (a Box of joint torques, real dynamics) and ``obs="state"`` (joint
angles, velocities and the tube position). ``sim_gap`` runs a perturbed "real" arm and
``domain_randomization`` draws one per episode (pixelreach.simgap).
"""

from __future__ import annotations

from collections import deque
from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np

from pixelreach.camera import (
    CameraSpec,
    gl_list,
    perturb_frame,
    projection_matrix,
    to_rgb_uint8,
    view_matrix,
)
from pixelreach.env import simgap
from pixelreach.env.objective import OBJECTIVES, WIN_LINKS, classify
from pixelreach.env.rewards import REWARDS, TABLE1, Reward
from pixelreach.sim import (
    CONTROLS,
    BulletSim,
    TubeSpec,
    World,
    box_distance,
    joint_torques,
    position_targets,
    velocity_targets,
)

STEP_SECONDS = 0.1  # one agent step = one frame of the original's 10 Hz camera
OBSERVATIONS = ("pixels", "state")
# obs="state" bounds: angles (rad), joint velocities (rad/s, clipped), tube centre (m). Finite,
# as Gymnasium's checker asks; the arm never comes near 50 rad/s at these torques.
STATE_BOUNDS = (np.pi, 50.0, 5.0)


class PixelReachEnv(gym.Env):
    """Touch the tube. Pixels and Discrete(2*dof) actions by default (a moves joint a//2, even +,
    odd -). control="torque": a Box in [-1, 1] per joint, the torque as a fraction of max_torque
    N·m (normalized, as Gymnasium's checker asks). obs="state": angles, velocities, tube."""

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
        obs: str = "pixels",
        max_torque: float = 20.0,
        torque_substeps: int = 12,
        gravity_compensation: bool = True,
        sim_gap: str | bool | simgap.SimGap | None = None,
        domain_randomization: bool = False,
    ):
        _check_choice("objective", objective, OBJECTIVES)
        _check_choice("obs", obs, OBSERVATIONS)
        _check_choice("reward", reward, REWARDS)
        _check_choice("control", control, CONTROLS)
        _check_choice("wrong_contact", wrong_contact, ("loss", "ignore"))
        _check_choice("render_mode", render_mode, (None, *self.metadata["render_modes"]))
        for name, value in (
            ("max_steps", max_steps),
            ("substeps", substeps),
            ("render_size", render_size),
            ("torque_substeps", torque_substeps),
        ):
            if not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{name} must be a positive integer, got {value!r}")
        for name, value in (
            ("joint_delta", joint_delta),
            ("velocity_delta", velocity_delta),
            ("velocity_max", velocity_max),
            ("max_torque", max_torque),
        ):
            if not value > 0:
                raise ValueError(f"{name} must be > 0, got {value!r}")
        lo, hi = target_x_range
        if not 0.0 < lo <= hi:
            raise ValueError(f"target_x_range must be 0 < low <= high, got {target_x_range!r}")
        if isinstance(sim_gap, simgap.SimGap):  # a hand-made arm (tests, notebooks)
            gap_name, gap_spec = "custom", sim_gap
        else:
            gap_name = simgap.resolve(sim_gap)  # ValueError naming the presets
            gap_spec = simgap.PRESETS[gap_name or simgap.DEFAULT]

        self.objective, self.control, self.max_steps = objective, control, int(max_steps)
        self.render_mode = render_mode
        self.substeps, self.joint_delta = int(substeps), joint_delta
        self.velocity_delta, self.velocity_max = velocity_delta, velocity_max
        self.target_x, self.target_randomize, self.target_x_range = (
            target_x,
            target_randomize,
            (lo, hi),
        )
        self.win_links = frozenset(win_links if win_links is not None else WIN_LINKS[objective])
        self.wrong_contact = wrong_contact

        if camera is None:
            camera = CameraSpec()
        elif isinstance(camera, dict):
            camera = CameraSpec(
                **{k: tuple(v) if isinstance(v, list) else v for k, v in camera.items()}
            )
        self.camera = camera  # the nominal camera; a sim gap may move the one that renders
        self.render_size = render_size
        self._set_camera(camera)

        table = TABLE1[objective]
        self.reward_fn = Reward(
            mode=reward,
            k=reward_k,
            max_steps=self.max_steps,
            gamma=gamma,
            alpha=table["alpha"] if reward_alpha is None else reward_alpha,
            epsilon=table["epsilon"] if reward_epsilon is None else reward_epsilon,
            alpha1=table["alpha1"] if reward_alpha1 is None else reward_alpha1,
            beta=table["beta"] if reward_beta is None else reward_beta,
        )

        self.obs_mode, self.max_torque = obs, float(max_torque)
        self.torque_substeps, self.gravity_compensation = int(torque_substeps), gravity_compensation
        sim_kw = {"timestep": STEP_SECONDS / self.torque_substeps} if control == "torque" else {}
        self.sim = BulletSim(gui=render_mode == "human", renderer=renderer, **sim_kw)
        self.world = World(self.sim, dof=dof, tube=TubeSpec(x=target_x), ground_z=ground_z)
        unknown = self.win_links - set(self.world.arm.link_index)
        if unknown:
            raise ValueError(f"win_links names unknown arm links: {sorted(unknown)}")
        self.arm = self.world.arm
        # contacts that end a move and an episode: every arm link, or only the winning ones
        self._stop = frozenset(self.arm.link_index) - {"world"}
        if wrong_contact == "ignore":
            self._stop = self.win_links
        self.n_joints = n = len(self.arm.joints)
        if control == "torque":
            self.world.torque_mode()
            self.action_space = gym.spaces.Box(-1.0, 1.0, (n,), np.float32)
        else:
            self.action_space = gym.spaces.Discrete(2 * n)
        if obs == "state":
            angle, speed, where = STATE_BOUNDS
            high = np.array([angle] * n + [speed] * n + [where] * 3, np.float32)
            self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        else:
            self.observation_space = gym.spaces.Box(
                0, 255, (camera.height, camera.width, 3), np.uint8
            )
        self.sim_gap, self.domain_randomization = gap_name, bool(domain_randomization)
        # what domain randomization draws within: the named preset, else the default one
        self._gap_radius = gap_spec
        self._gap: simgap.SimGap | None = None  # the perturbation in force; None = clean
        self._pending: deque = deque()  # actions still in flight (sim gap latency)
        if gap_name is not None and not self.domain_randomization:
            self._apply_gap(gap_spec)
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
            x = (
                self.np_random.uniform(*self.target_x_range)
                if self.target_randomize
                else self.target_x
            )
        self.world.place_tube(x)
        if self.domain_randomization:
            self._apply_gap(simgap.sample(self._gap_radius, self.np_random))
        elif self._gap is not None:
            self._pending = deque([None] * self._gap.latency)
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
        torque = self.control == "torque"
        action = np.array(action, dtype=np.float64) if torque else int(action)
        gap, gain, bias = self._gap, 1.0, 0.0
        if gap is not None:
            gain, bias = gap.gain, gap.offset
            if self._pending:  # latency: this action joins the queue, the oldest one acts
                self._pending.append(action)
                action = self._pending.popleft()
        touch = self._actuate(action, gain, bias)
        self._step += 1

        frame = self.arm.middle_frame()
        tip = self.arm.tip(frame)
        speed = float(np.linalg.norm(tip - self._tip)) / STEP_SECONDS
        self._tip = tip
        distance = self._distance(frame)

        outcome = classify(touch.links & self._stop, self.win_links)
        if outcome is None and touch.grounded:
            outcome = "ground"
        terminated = outcome is not None
        if not terminated and self._step >= self.max_steps:
            outcome = "timeout"
        reward, terms = self.reward_fn(outcome, distance, self._step)
        truncated = outcome == "timeout"
        info = self._info(outcome, distance, speed, terms)
        return self._observe(), reward, terminated, truncated, info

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
        """Everything that evolves within an episode (with torque control, joint velocities)."""
        gap = self._gap
        return {
            "angles": self.arm.angles.copy(),
            "targets": self._targets.copy(),
            "velocity": self._velocity.copy(),
            "step": self._step,
            "tip": self._tip.copy(),
            "tube_x": self.world.tube_x,
            "reward": dict(vars(self.reward_fn)),
            "np_random": self.np_random.bit_generator.state,
            "joint_velocities": self.arm.velocities.copy(),
            "gap": None if gap is None else gap.to_dict(),
            "pending": list(self._pending),
        }

    def set_state(self, state: dict[str, Any]) -> np.ndarray:
        """Restore ``get_state``'s snapshot; returns the observation seen in that state."""
        self.world.place_tube(state["tube_x"])
        if state.get("gap") is not None:
            self._apply_gap(simgap.SimGap.from_dict(state["gap"]))
        elif "gap" in state:
            self._apply_gap(simgap.NOMINAL)
        self._pending = deque(state.get("pending", ()))
        velocities = state.get("joint_velocities", np.zeros(self.n_joints))
        if self.control == "torque":  # the physics carries the velocities on
            self.arm.set_state(state["angles"], velocities)
        else:  # kinematic: the joints rest, the observation remembers the last step's motion
            self.arm.set_angles(state["angles"])
            self.arm.velocities = np.array(velocities, dtype=np.float64)
        self._targets = np.array(state["targets"])
        self._velocity = np.array(state["velocity"])
        self._step, self._tip = int(state["step"]), np.array(state["tip"])
        vars(self.reward_fn).update(state["reward"])
        self.np_random.bit_generator.state = state["np_random"]
        return self._observe()

    # -- helpers --------------------------------------------------------------------------------
    def _actuate(self, action, gain: float, bias: float):
        """Move the arm through one agent step (0.1 s); returns what it ran into."""
        if self.control == "torque":
            torques = joint_torques(action, self.max_torque, self.n_joints, gain, bias)
            return self.world.drive(
                torques, self.torque_substeps, self._stop, self.gravity_compensation
            )
        arm, before = self.arm, self.arm.angles
        if self.control == "position":
            self._targets = position_targets(
                self._targets, action, arm.lower, arm.upper, self.joint_delta, gain, bias
            )
            targets = self._targets
        else:
            targets, self._velocity = velocity_targets(
                arm.angles, self._velocity, action, arm.lower, arm.upper,
                self.velocity_delta, self.velocity_max, gain, bias,
            )  # fmt: skip
        touch = self.world.move(targets, self.substeps, self._stop)
        if self.obs_mode == "state":  # kinematic: the step's mean velocity
            arm.velocities = (arm.angles - before) / STEP_SECONDS
        return touch

    def _distance(self, frame) -> float:
        return box_distance(self.arm.middle_aabb(frame), self.world.tube_aabb())

    def _observe(self) -> np.ndarray:
        if self.obs_mode == "state":
            a, space = self.arm, self.observation_space
            tube = (self.world.tube_x, 0.0, self.world.spec.length / 2)
            state = np.concatenate([a.angles, a.velocities, tube]).astype(np.float32)
            return np.clip(state, space.low, space.high)
        raw = self.sim.render(self.camera.width, self.camera.height, self._view, self._proj)
        frame = to_rgb_uint8(raw, self.camera.width, self.camera.height)
        gap = self._gap
        if gap is not None and gap.frame_changed:
            frame = perturb_frame(frame, gap.color_gain, gap.pixel_noise, self.np_random)
        return frame

    # -- the sim gap ----------------------------------------------------------------------------
    def _set_camera(self, spec: CameraSpec) -> None:
        self._view = gl_list(view_matrix(spec))
        self._proj = gl_list(projection_matrix(spec))
        big = replace(spec, width=self.render_size, height=self.render_size)
        self._big = (big, gl_list(projection_matrix(big)))

    def _apply_gap(self, gap: simgap.SimGap) -> None:
        """Put ``gap`` in force: the camera that renders, masses and friction (torque control),
        and an empty latency queue. The nominal gap leaves the clean env's fast path."""
        self._gap = None if gap == simgap.NOMINAL else gap
        cam = self.camera
        if gap.camera_moved:
            cam = replace(
                cam,
                eye=tuple(np.add(cam.eye, gap.eye_shift)),
                target=tuple(np.add(cam.target, gap.target_shift)),
                fov=cam.fov + gap.fov_shift,
            )
        self._set_camera(cam)
        if self.control == "torque":
            self.arm.scale_mass(gap.mass_scale)
            self.arm.torque_mode(gap.friction)
        self._pending = deque([None] * gap.latency)

    @property
    def gap(self) -> simgap.SimGap:
        """The perturbation in force (the nominal arm when clean)."""
        return self._gap or simgap.NOMINAL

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
