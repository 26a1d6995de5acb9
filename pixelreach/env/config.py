"""The env's parameters, declared once: ``PixelReachEnv(**kwargs)``, ``gymnasium.make`` and the
``env`` node of the Hydra config all build this dataclass and run its ``validate``."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

from pixelreach import checks
from pixelreach.camera import CameraSpec, TopCameraSpec
from pixelreach.camera.view import MAX_PIXELS, MIN_PIXELS

# imported for what they register: the reward modes in files of their own, and workspace
from pixelreach.env import (  # noqa: F401
    reward_croomjm,
    reward_guarded,
    reward_kjames88,
    reward_luisfelipewb,
    reward_mitsunami,
    workspace,
)
from pixelreach.env.objective import OBJECTIVES
from pixelreach.env.registry import CONTROLS, REWARDS, ROBOTS, TASKS
from pixelreach.env.rewards import Reward  # importing it registers the reward modes
from pixelreach.env.simgap import PRESETS, SimGap, resolve

OBSERVATIONS = ("pixels", "state")
PLACEMENTS = ("line", "annulus")
STEP_SECONDS = 0.1  # step_seconds' default: one frame of the original's 10 Hz camera
MAX_PHYSICS_STEP = 1 / 60  # s: pybullet's joint dynamics go unstable on much longer steps


def _span(key: str, value, reach: tuple[float, float], unit: str) -> None:
    """A [lo, hi] pair of finite numbers inside ``reach``: the message names the arm's reach."""
    ok = isinstance(value, (list, tuple)) and len(value) == 2
    ok = ok and all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in value)
    ok = ok and all(map(math.isfinite, value)) and value[0] <= value[1]
    checks.require(key, value, ok, "must be [lo, hi], two finite numbers with lo <= hi")
    low, high = reach
    checks.require(
        key,
        list(value),
        low <= value[0] and value[1] <= high,
        f"is outside the arm's reach: must lie within [{low:.4g}, {high:.4g}] {unit}",
    )


def _turning(robot) -> str:
    """The robot's DoFs that turn its base, for a message."""
    dofs = [d for d, joints in robot.controlled.items() if robot.base_joint in joints]
    return "/".join(map(str, dofs))


@dataclass
class EnvConfig:
    robot: str = "udacity"
    """A registered robot (one class each, sim/robots/); the default, udacity, is the original's."""
    objective: str = "arm"
    """Which parts may touch the tube: "arm" (any link) or "gripper" (the gripper base only)."""
    reward: str = "report"
    """A registered reward mode (one class each, env/rewards.py); the default, report, is the
    report's, defined for the tube."""
    control: str = "position"
    """A registered control mode (one class each, env/actuation.py); the default, position,
    nudges one joint's target by ±joint_delta per action."""
    dof: int = 2
    """Controlled joints, one of the robot's: udacity takes 2 (base locked, the original) or 3."""
    task: str = "tube"
    """A registered task (env/task.py, env/point_reach.py); the default, tube, is the original's:
    touch the tube."""
    max_steps: int = 100
    """Timeout (agent steps of step_seconds)."""
    step_seconds: float = STEP_SECONDS
    """Duration of one agent step (s): the control and camera period, 0.1 = the original's 10 Hz.
    Tip speeds, kinematic joint velocities, the moving tube and the torque physics step
    (step_seconds / torque_substeps) follow it."""
    camera: CameraSpec = field(default_factory=CameraSpec)
    camera2: TopCameraSpec | None = None
    """A second camera whose frame is stacked after the first's: pixels become (H, W, 6). Its
    defaults look straight down on the whole floor the arm reaches ({} = that pose); it must
    have camera's width and height. null = one camera."""
    renderer: str = "tiny"
    """"tiny" (TinyRenderer: CPU, headless, deterministic) or "egl" (GPU, optional)."""
    render_size: int = 256
    """Side of render()'s rgb_array view (pixels); the observation uses camera.width/height."""
    substeps: int = 4
    """Collision checks along each position/velocity step's joint sweep (count)."""
    joint_delta: float | None = None
    """Position-control increment (rad per action); null = the robot's (udacity: 0.15, the
    original's actionJointDelta)."""
    velocity_delta: float = 0.1
    """Velocity-control increment (rad/step per action; actionVelDelta)."""
    velocity_max: float = 0.2
    """Velocity-control clamp (rad/step; VELOCITY_MAX)."""
    ground_z: float = 0.05
    """Ground contact when the probe's lowest point (udacity: gripper_middle's) is at or below
    this height (metres)."""
    win_links: list[str] | None = None
    """Arm links whose touch wins; null = the objective's (every link, or the gripper base)."""
    wrong_contact: str = "loss"
    """For objective gripper: "loss" ends the episode on another link's touch; "ignore"."""
    target_x: float | None = None
    """Tube centre along x (metres); null = the robot's (udacity: 1.15)."""
    target_randomize: bool = False
    """Draw the tube's x per episode from target_x_range (the original's optional challenge)."""
    target_x_range: list[float] | None = None
    """Range of the randomized (and of the moving) tube's x (metres); null = the robot's
    (udacity: [0.9, 1.3])."""
    target_speed: float = 0.0
    """Speed of the moving tube (m/s; 0 = still): it slides along x within target_x_range,
    turning at the ends, from a start x and direction drawn per episode (target_randomize not
    needed; reset options target_x and target_direction = +1/-1 set them)."""
    target_placement: str = "line"
    """"line" (on the x axis: target_x, target_randomize, target_speed) or "annulus" (drawn per
    episode anywhere in target_radius_range x target_angle_range around the base; dof=3)."""
    target_radius_range: list[float] | None = None
    """Annulus: tube centre's distance from the base's axis (metres), drawn uniform in area;
    null = the robot's (udacity: [0.9, 1.3])."""
    target_angle_range: list[float] = field(default_factory=lambda: [-0.75, 0.75])
    """Annulus: tube centre's bearing about the base's z axis (rad, 0 = +x, + toward +y); must
    lie within ±base_limit."""
    base_limit: float | None = None
    """The base joint's range, ±base_limit (rad); null = the robot's URDF's (udacity: 0.75, the
    original's). It bounds position/velocity control and is the torque arm's end stop."""
    reward_k: float = 10.0
    """K (REWARD_WIN): win K(2 - t/t_max), ground and wrong contact -K, timeout -2K."""
    reward_alpha: float | None = None
    """Low-pass coefficient of the distance change, in [0, 1]; null = the objective's Table 1."""
    reward_epsilon: float | None = None
    """Standing-still penalty offset, in [0, 1]; null = Table 1."""
    reward_alpha1: float | None = None
    """Exponential slope (per metre, < 0); null = Table 1."""
    reward_beta: float | None = None
    """Continuous reward scale (> 0); null = Table 1."""
    reward_loss: float | None = None
    """reward=linear: every loss (ground, wrong contact, timeout) is -reward_loss; null = -K."""
    reward_scale: float = 1.0
    """reward=linear: interim reward per metre of low-passed approach per step (> 0)."""
    reward_offset: float = 0.0
    """reward=linear: added to every interim reward (reward per step; < 0 makes idling cost)."""
    gamma: float = Reward.gamma  # declared once, beside the shaping that uses it
    """Discount of the potential-based shaping term; training sets it from agent.gamma."""
    action_penalty: float = 0.0
    """Energy cost per step: an "action" reward term -action_penalty * ||a||^2 (reward per
    squared action fraction; torque: a in [-1, 1] per joint, clipped; a discrete action moves
    one joint by one increment, ||a||^2 = 1). 0 = off, no term."""
    goal_tolerance: float = 0.05
    """Point task: the tip within this distance of the goal reaches it (metres, > 0)."""
    goal_marker_radius: float | None = None
    """Point task: radius of the drawn goal sphere a camera sees (metres); None = goal_tolerance."""
    goal_radius_range: list[float] | None = None
    """Point task: goal distance from the shoulder's pivot (metres), drawn uniform in area;
    null = the robot's (udacity: [0.9, 1.45] from joint1's pivot at (x, z) = (0, 0.3), within
    the tip's reach of [0.816, 1.505] with the elbow bent forward)."""
    goal_angle_range: list[float] | None = None
    """Point task: goal tilt about the shoulder's pivot from the vertical toward +x (rad, the
    shoulder's sense: 0 = straight up, pi/2 = level), reachable at every radius and clear of the
    ground; null = the robot's (udacity: [0.3, 1.5])."""
    reach_ends_episode: bool = True
    """Point task: reaching the goal ends the episode (terminated); false lets it run on to
    max_steps (to watch overshoot: outcome "win" on each step within the tolerance)."""
    obs: str = "pixels"
    """"pixels" (RGB frames) or "state" (joint angles rad, velocities rad/s, and the task's
    target m: the tube's centre or the goal point)."""
    state_offset: bool = False
    """obs=state: also show the target minus the part that must reach it (m): the gripper's box
    centre for the tube, the tip for the point; false = the state as the lesson's SAC sees it."""
    max_torque: float | None = None
    """Torque-control bound per joint (N·m); actions in [-1, 1] are fractions of it. null = the
    robot's (udacity: 20)."""
    torque_substeps: int = 12
    """Physics steps per agent step under torque control (count; 12 = 120 Hz at 0.1 s)."""
    hard_joint_limits: bool = False
    """Torque control: joint limits as hard end stops (a joint past one is put back on it, its
    outward velocity dropped). false = pybullet's own limit constraint, which also holds with
    the motors off but is soft (~0.04 rad overshoot at 20 N·m): the torque arm as before."""
    gravity_compensation: bool = True
    """Torque control adds the nominal arm's gravity torques (N·m), as a real arm's controller."""
    sim_gap: str | None = None
    """Perturbed "real" arm: none | mild | default | harsh (pixelreach.env.simgap); null = clean."""
    domain_randomization: bool = False
    """Draw a new perturbed arm each episode, within sim_gap's deviations (default's if null)."""

    def __post_init__(self):
        if isinstance(self.camera, dict):
            self.camera = CameraSpec(**self.camera)
        if isinstance(self.camera2, dict):
            self.camera2 = TopCameraSpec(**self.camera2)

    @property
    def state_size(self) -> int:
        """Length of the obs=state vector: angles and velocities, the target, its offset."""
        return 2 * self.dof + (6 if self.state_offset else 3)

    def validate(self, prefix: str = "") -> EnvConfig:
        """Raise ConfigError ``<prefix><key>=<value> <bound>`` for the first bad field."""
        p = prefix
        checks.choice(f"{p}robot", self.robot, ROBOTS.names())
        robot = ROBOTS[self.robot]
        for key, value in robot.workspace.items():  # the robot's, written in as joint_delta is
            if getattr(self, key) is None:
                setattr(self, key, list(value) if isinstance(value, tuple) else value)
        if self.base_limit is None:
            self.base_limit = robot.base_limit
        if self.joint_delta is None:  # the robot's, written in (what results.json records)
            self.joint_delta = robot.increment
        if self.max_torque is None:
            self.max_torque = robot.max_torque
        checks.choice(f"{p}objective", self.objective, OBJECTIVES)
        checks.choice(f"{p}reward", self.reward, REWARDS.names())
        checks.choice(f"{p}control", self.control, CONTROLS.names())
        checks.choice(f"{p}obs", self.obs, OBSERVATIONS)
        offset_shown = not self.state_offset or self.obs == "state"  # else ignored silently
        checks.require(f"{p}state_offset", self.state_offset, offset_shown, "needs obs=state")
        checks.choice(f"{p}renderer", self.renderer, ("tiny", "egl"))
        checks.choice(f"{p}wrong_contact", self.wrong_contact, ("loss", "ignore"))
        dofs = tuple(robot.controlled)  # the robot's (udacity: 2, 3)
        checks.integer(f"{p}dof", self.dof, 1)
        checks.require(
            f"{p}dof",
            self.dof,
            self.dof in dofs,
            f"must be one of robot={self.robot}'s dofs: {', '.join(map(str, dofs))}",
        )
        checks.integer(f"{p}max_steps", self.max_steps, 1, 100_000)
        checks.integer(f"{p}render_size", self.render_size, MIN_PIXELS, MAX_PIXELS)
        checks.integer(f"{p}substeps", self.substeps, 1, 64)
        checks.integer(f"{p}torque_substeps", self.torque_substeps, 1, 1000)
        # One increment may sweep at most a joint's whole range (udacity: 2.75 rad).
        joint_span = robot.reach.joint_range[1] - robot.reach.joint_range[0]
        checks.positive(f"{p}joint_delta", self.joint_delta, joint_span)
        checks.positive(f"{p}velocity_max", self.velocity_max, joint_span)
        checks.positive(f"{p}velocity_delta", self.velocity_delta, joint_span)
        # Above the probe's lowest point at rest every episode would end at reset.
        checks.within(f"{p}ground_z", self.ground_z, 0.0, robot.ground_z_max)
        checks.finite(f"{p}target_x", self.target_x)
        low, high = robot.tube_reach
        checks.require(
            f"{p}target_x",
            self.target_x,
            low <= self.target_x <= high,
            f"is outside the arm's reach: must be in [{low}, {high}] m",
        )
        _span(f"{p}target_x_range", self.target_x_range, robot.tube_reach, "m")
        checks.choice(f"{p}task", self.task, TASKS.names())
        checks.positive(f"{p}step_seconds", self.step_seconds, 10.0)
        dt = CONTROLS[self.control].sim_timestep(self)
        if dt is not None:  # a mode integrated by pybullet's dynamics
            checks.require(
                f"{p}step_seconds",
                self.step_seconds,
                dt <= MAX_PHYSICS_STEP,
                f"with torque_substeps={self.torque_substeps} makes a physics step of {dt:.4g} s:"
                f" must be <= 1/60 s (raise torque_substeps)",
            )
        self._check_tube_placement(p, robot)
        self._check_point_task(p, robot)
        TASKS[self.task].check_config(self, p)
        checks.within(f"{p}action_penalty", self.action_penalty, 0.0, 1e6)
        if self.win_links is not None:
            checks.require(
                f"{p}win_links",
                self.win_links,
                len(self.win_links) > 0 and set(self.win_links) <= set(robot.links),
                f"must name links of robot={self.robot}: {', '.join(robot.links)}",
            )
        checks.positive(f"{p}reward_k", self.reward_k, 1e6)
        for key, low, high in (("alpha", 0.0, 1.0), ("epsilon", 0.0, 1.0), ("alpha1", -1e3, 0.0)):
            value = getattr(self, f"reward_{key}")
            if value is not None:
                checks.within(f"{p}reward_{key}", value, low, high)
        if self.reward_alpha1 is not None:
            checks.require(
                f"{p}reward_alpha1", self.reward_alpha1, self.reward_alpha1 < 0, "must be < 0"
            )
        if self.reward_beta is not None:
            checks.positive(f"{p}reward_beta", self.reward_beta, 1e6)
        if self.reward_loss is not None:
            checks.positive(f"{p}reward_loss", self.reward_loss, 1e6)
        checks.positive(f"{p}reward_scale", self.reward_scale, 1e6)
        checks.within(f"{p}reward_offset", self.reward_offset, -1e6, 1e6)
        checks.within(f"{p}gamma", self.gamma, 0.0, 1.0)
        checks.positive(f"{p}max_torque", self.max_torque, robot.torque_limit)
        if not isinstance(self.sim_gap, SimGap):  # a hand-made SimGap checks itself
            try:
                self.sim_gap = resolve(self.sim_gap)  # "true" -> the default preset
            except ValueError:
                checks.choice(f"{p}sim_gap", self.sim_gap, (*PRESETS, "true", "null"))
        self.camera.validate(f"{p}camera.")
        if self.camera2 is not None:
            self.camera2.validate(f"{p}camera2.")
            for key in ("width", "height"):
                value, want = getattr(self.camera2, key), getattr(self.camera, key)
                checks.require(
                    f"{p}camera2.{key}",
                    value,
                    value == want,
                    f"must equal camera.{key}={want} (the two frames are stacked as channels)",
                )
        return self

    def _check_tube_placement(self, p: str, robot) -> None:
        checks.within(f"{p}target_speed", self.target_speed, 0.0, 10.0)
        checks.choice(f"{p}target_placement", self.target_placement, PLACEMENTS)
        checks.positive(f"{p}base_limit", self.base_limit, math.pi)
        _span(f"{p}target_radius_range", self.target_radius_range, robot.tube_reach, "m")
        bearing = (-self.base_limit, self.base_limit)
        if self.target_placement != "annulus":  # the angle range waits for its base_limit
            bearing = (-math.pi, math.pi)
        _span(f"{p}target_angle_range", self.target_angle_range, bearing, "rad (±base_limit)")
        if self.target_placement == "annulus":
            checks.require(
                f"{p}target_placement",
                self.target_placement,
                robot.base_joint in robot.controlled[self.dof],
                f"needs dof={_turning(robot)} (the base turns to face the tube), "
                f"got dof={self.dof}",
            )
            checks.require(
                f"{p}target_speed",
                self.target_speed,
                self.target_speed == 0,
                "slides the tube along x: needs target_placement=line",
            )

    def _check_point_task(self, p: str, robot) -> None:
        checks.positive(f"{p}goal_tolerance", self.goal_tolerance, 0.5)
        radii = workspace.radius_reach(robot.reach)
        _span(f"{p}goal_radius_range", self.goal_radius_range, radii, "m")
        reach = workspace.angle_reach(robot.reach, *self.goal_radius_range)
        _span(f"{p}goal_angle_range", self.goal_angle_range, reach, "rad at those radii")
        modes = [m for m, mode in REWARDS.items() if mode.suits(TASKS[self.task])]
        checks.require(
            f"{p}reward",
            self.reward,
            self.reward in modes,
            f"is not for task={self.task}: it takes {', '.join(modes)}",
        )
