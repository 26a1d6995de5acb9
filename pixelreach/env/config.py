"""The env's parameters, declared once: ``PixelReachEnv(**kwargs)``, ``gymnasium.make`` and the
``env`` node of the Hydra config all build this dataclass and run its ``validate``."""

from __future__ import annotations

from dataclasses import dataclass, field

from pixelreach import checks
from pixelreach.camera import CameraSpec
from pixelreach.env.objective import OBJECTIVES
from pixelreach.env.rewards import REWARDS
from pixelreach.env.simgap import PRESETS, SimGap, resolve
from pixelreach.sim import ARM_LINKS, CONTROLS

OBSERVATIONS = ("pixels", "state")
# Where the tube can stand and still be touched: the arm (joint1 at 0.3 m, 0.71 m to joint2,
# 0.795 m on to the tip, joints within [-0.75, 2.0] rad) sweeps the tube's height from x ≈ 0.5 m
# out to x ≈ 1.5 m.
TUBE_X_REACH = (0.5, 1.5)


@dataclass
class EnvConfig:
    objective: str = "arm"
    """Which parts may touch the tube: "arm" (any link) or "gripper" (the gripper base only)."""
    reward: str = "report"
    """report | sparse | shaped | misshaped | potential (pixelreach.env.rewards)."""
    control: str = "position"
    """"position" (target ±joint_delta), "velocity" (velocity ±velocity_delta) or "torque"."""
    dof: int = 2
    """Controlled joints: 2 (base locked, the original) or 3 (base unlocked)."""
    max_steps: int = 100
    """Timeout (agent steps of 0.1 s)."""
    camera: CameraSpec = field(default_factory=CameraSpec)
    renderer: str = "tiny"
    """"tiny" (TinyRenderer: CPU, headless, deterministic) or "egl" (GPU, optional)."""
    render_size: int = 256
    """Side of render()'s rgb_array view (pixels); the observation uses camera.width/height."""
    substeps: int = 4
    """Collision checks along each position/velocity step's joint sweep (count)."""
    joint_delta: float = 0.15
    """Position-control increment (rad per action; the original's actionJointDelta)."""
    velocity_delta: float = 0.1
    """Velocity-control increment (rad/step per action; actionVelDelta)."""
    velocity_max: float = 0.2
    """Velocity-control clamp (rad/step; VELOCITY_MAX)."""
    ground_z: float = 0.05
    """Ground contact when gripper_middle's lowest point is at or below this height (metres)."""
    win_links: list[str] | None = None
    """Arm links whose touch wins; null = the objective's (every link, or the gripper base)."""
    wrong_contact: str = "loss"
    """For objective gripper: "loss" ends the episode on another link's touch; "ignore"."""
    target_x: float = 1.15
    """Tube centre along x (metres)."""
    target_randomize: bool = False
    """Draw the tube's x per episode from target_x_range (the original's optional challenge)."""
    target_x_range: list[float] = field(default_factory=lambda: [0.9, 1.3])
    """Range of the randomized tube x (metres)."""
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
    gamma: float = 0.9
    """Discount of the potential-based shaping term; training sets it from agent.gamma."""
    obs: str = "pixels"
    """"pixels" (RGB frames) or "state" (joint angles rad, velocities rad/s, tube centre m)."""
    max_torque: float = 20.0
    """Torque-control bound per joint (N·m); actions in [-1, 1] are fractions of it."""
    torque_substeps: int = 12
    """Physics steps per 0.1 s agent step under torque control (count; 12 = 120 Hz)."""
    gravity_compensation: bool = True
    """Torque control adds the nominal arm's gravity torques (N·m), as a real arm's controller."""
    sim_gap: str | None = None
    """Perturbed "real" arm: none | mild | default | harsh (pixelreach.env.simgap); null = clean."""
    domain_randomization: bool = False
    """Draw a new perturbed arm each episode, within sim_gap's deviations (default's if null)."""

    def __post_init__(self):
        if isinstance(self.camera, dict):
            self.camera = CameraSpec(**self.camera)

    def validate(self, prefix: str = "") -> EnvConfig:
        """Raise ConfigError ``<prefix><key>=<value> <bound>`` for the first bad field."""
        p = prefix
        checks.choice(f"{p}objective", self.objective, OBJECTIVES)
        checks.choice(f"{p}reward", self.reward, REWARDS)
        checks.choice(f"{p}control", self.control, CONTROLS)
        checks.choice(f"{p}obs", self.obs, OBSERVATIONS)
        checks.choice(f"{p}renderer", self.renderer, ("tiny", "egl"))
        checks.choice(f"{p}wrong_contact", self.wrong_contact, ("loss", "ignore"))
        checks.integer(f"{p}dof", self.dof, 2, 3)
        checks.integer(f"{p}max_steps", self.max_steps, 1, 100_000)
        checks.integer(f"{p}render_size", self.render_size, 8, 2048)
        checks.integer(f"{p}substeps", self.substeps, 1, 64)
        checks.integer(f"{p}torque_substeps", self.torque_substeps, 1, 1000)
        # One increment may sweep at most a joint's whole range (2.75 rad).
        checks.positive(f"{p}joint_delta", self.joint_delta, 2.75)
        checks.positive(f"{p}velocity_max", self.velocity_max, 2.75)
        checks.positive(f"{p}velocity_delta", self.velocity_delta, 2.75)
        # Above the probe's lowest point at rest (1.735 m) every episode would end at reset.
        checks.within(f"{p}ground_z", self.ground_z, 0.0, 1.7)
        checks.within(f"{p}target_x", self.target_x, *TUBE_X_REACH)
        checks.interval(f"{p}target_x_range", self.target_x_range, *TUBE_X_REACH)
        if self.win_links is not None:
            checks.require(
                f"{p}win_links",
                self.win_links,
                len(self.win_links) > 0 and set(self.win_links) <= set(ARM_LINKS),
                f"must name arm links: {', '.join(ARM_LINKS)}",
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
        checks.within(f"{p}gamma", self.gamma, 0.0, 1.0)
        checks.positive(f"{p}max_torque", self.max_torque, 1000.0)
        if not isinstance(self.sim_gap, SimGap):  # a hand-made SimGap checks itself
            try:
                self.sim_gap = resolve(self.sim_gap)  # "true" -> the default preset
            except ValueError:
                checks.choice(f"{p}sim_gap", self.sim_gap, (*PRESETS, "true", "null"))
        self.camera.validate(f"{p}camera.")
        return self
