"""The typed schema behind conf/: Hydra checks types at composition, ``validate`` checks ranges.

``python train.py`` composes conf/config.yaml onto ``Config``; an unknown key or a value of the
wrong type is refused by Hydra before anything runs, and ``validate`` refuses out-of-range values
with one line naming the key.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import DictConfig, OmegaConf

from pixelreach.dqn import AgentConfig
from pixelreach.env.objective import OBJECTIVES
from pixelreach.env.rewards import REWARDS
from pixelreach.env.simgap import PRESETS, resolve
from pixelreach.sim import CONTROLS


@dataclass
class CameraConfig:
    width: int = 64
    """Frame width (pixels); the network input width (INPUT_WIDTH)."""
    height: int = 64
    """Frame height (pixels) (INPUT_HEIGHT)."""
    eye: list[float] = field(default_factory=lambda: [0.5, -3.0, 0.85])
    """Camera position (metres)."""
    target: list[float] = field(default_factory=lambda: [0.5, 0.0, 0.85])
    """Point the camera looks at (metres)."""
    fov: float = 60.0
    """Vertical field of view (degrees)."""


@dataclass
class EnvConfig:
    objective: str = "arm"
    """Set by the objective group: "arm" (any link touches) or "gripper" (gripper base only)."""
    reward: str = "report"
    """Set by the reward group: report | sparse | shaped | misshaped | potential."""
    control: str = "position"
    """"position" (target +-joint_delta) or "velocity" (velocity +-velocity_delta)."""
    dof: int = 2
    """Controlled joints: 2 (base locked, the original) or 3 (base unlocked)."""
    max_steps: int = 100
    """Timeout (agent steps of 0.1 s)."""
    camera: CameraConfig = field(default_factory=CameraConfig)
    renderer: str = "tiny"
    """"tiny" (TinyRenderer: CPU, headless, deterministic) or "egl" (GPU, optional)."""
    substeps: int = 4
    """Collision checks along each step's joint sweep (count)."""
    joint_delta: float = 0.15
    """Position-control increment (rad per action)."""
    velocity_delta: float = 0.1
    """Velocity-control increment (rad/step per action)."""
    velocity_max: float = 0.2
    """Velocity-control clamp (rad/step)."""
    ground_z: float = 0.05
    """Ground contact when gripper_middle's lowest point is at or below this height (metres)."""
    wrong_contact: str = "loss"
    """For objective gripper: "loss" ends the episode on another link's contact; "ignore"."""
    target_x: float = 1.15
    """Tube centre along x (metres)."""
    target_randomize: bool = False
    """Draw the tube's x per episode from target_x_range (the original's challenge)."""
    target_x_range: list[float] = field(default_factory=lambda: [0.9, 1.3])
    """Range of the randomized tube x (metres)."""
    reward_k: float = 10.0
    """K = REWARD_WIN: win K(2 - t/t_max), ground and wrong contact -K, timeout -2K."""
    reward_alpha: float | None = None
    """Low-pass coefficient of the distance change; None = Table 1 of the report."""
    reward_epsilon: float | None = None
    """Standing-still penalty offset; None = Table 1."""
    reward_alpha1: float | None = None
    """Exponential slope (per metre, < 0); None = Table 1."""
    reward_beta: float | None = None
    """Continuous reward scale; None = Table 1."""
    obs: str = "pixels"
    """"pixels" (RGB frames, the DQN's input) or "state" (joint angles rad, velocities rad/s,
    tube centre m; float32)."""
    max_torque: float = 20.0
    """Torque-control bound per joint (N·m); control=torque actions in [-1, 1] are fractions."""
    torque_substeps: int = 12
    """Physics steps per 0.1 s agent step under torque control (count; 12 = 120 Hz)."""
    gravity_compensation: bool = True
    """Torque control adds the nominal arm's gravity torques (N·m), as a real arm's controller."""
    sim_gap: str | None = None
    """Perturbed "real" arm: none | mild | default | harsh (pixelreach.simgap); null = clean."""
    domain_randomization: bool = False
    """Draw a new perturbed arm each episode, within +-sim_gap's deviations (default's if null)."""

    def __post_init__(self):
        for key, value, choices in (
            ("objective", self.objective, OBJECTIVES),
            ("reward", self.reward, REWARDS),
            ("env.control", self.control, CONTROLS),
            ("env.renderer", self.renderer, ("tiny", "egl")),
            ("env.wrong_contact", self.wrong_contact, ("loss", "ignore")),
        ):
            _choice(key, value, choices)
        _check("env.dof", self.dof in (2, 3), self.dof, "must be 2 or 3")
        for key in ("max_steps", "substeps"):
            _check(f"env.{key}", getattr(self, key) >= 1, getattr(self, key), "must be >= 1")
        for key in ("joint_delta", "velocity_delta", "velocity_max", "reward_k"):
            _check(f"env.{key}", getattr(self, key) > 0, getattr(self, key), "must be > 0")
        _check("env.camera.width", self.camera.width >= 8, self.camera.width, "must be >= 8")
        _check("env.camera.height", self.camera.height >= 8, self.camera.height, "must be >= 8")
        _check(
            "env.camera.fov", 1 <= self.camera.fov <= 170, self.camera.fov, "must be in [1, 170]"
        )
        _choice("env.obs", self.obs, ("pixels", "state"))
        _check("env.max_torque", self.max_torque > 0, self.max_torque, "must be > 0")
        _check(
            "env.torque_substeps", self.torque_substeps >= 1, self.torque_substeps, "must be >= 1"
        )
        try:
            self.sim_gap = resolve(self.sim_gap)  # "true" -> the default preset
        except ValueError:
            _choice("env.sim_gap", self.sim_gap, (*PRESETS, "null"))


@dataclass
class TrainConfig:
    episodes: int = 300
    """Training episodes (runs, in the report's words)."""
    checkpoint_every: int = 50
    """Checkpoint period (episodes); one is also written at the end and on Ctrl-C."""
    resume: str | None = None
    """A run directory or checkpoint file to continue from."""
    video_episodes: int = 2
    """Greedy episodes recorded at the end (mp4 + TensorBoard frame strips)."""
    torch_threads: int = 0
    """torch intra-op threads; 0 = 1 (fastest for this small net, and safe in parallel sweeps)."""
    progress: bool = True
    """Show a progress bar."""
    repeats: int = 1
    """Seeds trained in this job, seed..seed+repeats-1, each in seed_<n>/; the job returns
    their mean accuracy (for sweepers that should score a setting over several seeds)."""

    def __post_init__(self):
        _check("train.episodes", self.episodes >= 1, self.episodes, "must be >= 1")
        _check(
            "train.checkpoint_every",
            self.checkpoint_every >= 1,
            self.checkpoint_every,
            "must be >= 1",
        )
        _check(
            "train.video_episodes", self.video_episodes >= 0, self.video_episodes, "must be >= 0"
        )
        _check("train.torch_threads", self.torch_threads >= 0, self.torch_threads, "must be >= 0")
        _check("train.repeats", self.repeats >= 1, self.repeats, "must be >= 1")


@dataclass
class Config:
    seed: int = 0
    """Seeds torch, numpy, the env and the agent."""
    lr: float = 0.01
    """Learning rate (LEARNING_RATE); agent.lr follows it."""
    device: str = "auto"
    """"auto" (cuda when available), "cpu" or "cuda"."""
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self):
        _choice("device", self.device, ("auto", "cpu", "cuda"))
        try:
            self.agent.validate()
        except ValueError as err:
            raise ValueError(str(err).replace("AgentConfig.", "agent.")) from None
        # The DQN needs discrete actions and image observations; torque/state are the lesson's.
        for key, value, ok in (
            ("env.control", self.env.control, ("position", "velocity")),
            ("env.obs", self.env.obs, ("pixels",)),
        ):
            _check(
                key,
                value in ok,
                value,
                f"is for python -m pixelreach.lesson; the DQN takes {' or '.join(ok)}",
            )

    @staticmethod
    def from_dict(saved: dict) -> Config:
        """Rebuild (and re-check) a config saved with dataclasses.asdict."""
        return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(Config), saved))


def run_dir_of(resume: str | None, fresh: str) -> str:
    """Hydra's run dir: a resumed run continues in its own directory."""
    if not resume:
        return fresh
    path = Path(resume).expanduser()
    return str(path.parent if path.suffix == ".pt" else path)


def register() -> None:
    ConfigStore.instance().store(name="schema", node=Config)
    if not OmegaConf.has_resolver("run_dir"):
        OmegaConf.register_new_resolver("run_dir", run_dir_of)


def validate(cfg: DictConfig) -> Config:
    """The typed, range-checked config; raises ValueError naming the offending key."""
    return OmegaConf.to_object(cfg)


def env_kwargs(env: EnvConfig) -> dict[str, Any]:
    """PixelReachEnv arguments from the env config."""
    kw = asdict(env)  # PixelReachEnv turns the camera dict into a CameraSpec itself
    kw["target_x_range"] = tuple(kw["target_x_range"])
    return kw


def _choice(key: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"{key}={value!r} is not one of {', '.join(map(str, choices))}")


def _check(key: str, ok: bool, value, what: str) -> None:
    if not ok:
        raise ValueError(f"{key}={value!r} {what}")
