"""Hyperparameters of the SAC and TD3 agents, with the papers' defaults.

SAC: Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and Applications" (its hyperparameter
table). TD3: Fujimoto et al. 2018, "Addressing Function Approximation Error in Actor-Critic
Methods"; where the authors' later code changed a paper value (lr, batch, network width), the
later value is the default and the field's docstring says so.

validate(prefix) raises checks.ConfigError("<prefix><field>=<value!r> <bound>"), the one format
of every config in pixelreach.
"""

from __future__ import annotations

from dataclasses import dataclass

from pixelreach import checks
from pixelreach.rl.frames import ACTIVATIONS

LOG_STD_BOUND = 20.0  # exp(±40) is a normal float32; exp(±89) is not
ALPHA_MAX = 1e6  # entropy temperature (reward units per nat)
# action units: actions lie in [-1, 1], so a noise std or clip past the range's width only
# saturates the action at ±1
ACTION_WIDTH = 2.0
MAX_FRAME_STACK = 16  # frames: 1.6 s of motion at 0.1 s a step
MAX_SHIFT = 16  # pixels: a quarter of a 64 x 64 frame
MAX_FEATURES = 4096  # encoder outputs: a 64 x 64 frame's trunk gives 800
TARGET_ENTROPY_BOUND = 1e3  # nats: a squashed Gaussian's is within ±22 per joint
# agent steps: past ~1/(1 - gamma) steps the return is mostly the exploring policy's, not the
# learner's
MAX_N_STEP = 100


@dataclass
class OffPolicyConfig:
    """Fields shared by the off-policy actor-critic agents; nothing about the environment."""

    lr: float = 3e-4
    """Adam learning rate of every network and of log alpha (per optimizer step); SAC: 3e-4."""
    batch_size: int = 256
    """Transitions per gradient update (transitions); SAC: 256."""
    replay_size: int = 1_000_000
    """Replay capacity (transitions); 10^6 in both papers."""
    gamma: float = 0.99
    """Discount factor per agent step (dimensionless, in [0, 1]); 0.99 in both papers."""
    tau: float = 0.005
    """Polyak weight of the online net in each target update (fraction per update); 0.005."""
    hidden_sizes: tuple[int, ...] = (256, 256)
    """Hidden layer widths of the actor and of each critic (units); SAC: two layers of 256."""
    learning_starts: int = 10_000
    """Agent steps of uniform random actions before learning starts (agent steps); TD3: 10^4."""
    updates_per_step: int = 1
    """Gradient updates per learn() call, i.e. per agent step (count); 1 in both papers."""
    n_step: int = 1
    """Rewards summed before bootstrapping (agent steps); 1 = the papers' one-step target,
    DrQ-v2: 3. Cut at an episode's end: terminated stops bootstrapping, truncated bootstraps
    from the last observation."""
    policy_average: float = 0.0
    """Polyak weight of the online actor (and encoder) in each update of averaged copies that
    greedy episodes act with (fraction per update; rl/average.py); 0 = greedy episodes act
    with the online actor. Training never reads the copies."""
    backward: str = "manual"
    """How an update's gradients are computed: "manual" (sac/fast.py, the default: faster from
    the state) or "autograd" (sac.py's and td3.py's readable update; the same numbers, bit for
    bit). From pixels, manual writes the MLPs' gradients by hand and autograd carries them on
    through the encoder's convolutions."""
    # From pixels only (env.obs=pixels; a state refuses values other than these defaults)
    frame_stack: int = 1
    """Frames stacked as channels, newest last (frames): 3 shows velocities; 1 = one frame."""
    augment_shift: int = 0
    """DrQ's random shift: pad each replayed frame by this many pixels (edge copies) and crop
    back at a random offset (pixels); 0 = off. DrQ used 4 at 84 x 84."""
    feature_dim: int = 50
    """Width of the encoder's output, what the actor and critics read (features); DrQ: 50."""
    encoder_tau: float = 0.05
    """Polyak weight of the online encoder in each update of its target copy (fraction per
    target update); DrQ: 0.05, faster than the critic's."""
    encoder_activation: str = "leaky_relu"
    """The conv trunk's nonlinearity: "leaky_relu" (slope 0.01 below zero: the trunk cannot
    die) or "relu" (the DQN's; one seed in five of reach_sac_pixels' died, giving the same
    output for every frame, and never learned)."""

    def validate(self, prefix: str = "") -> OffPolicyConfig:
        """Raise ConfigError naming the first bad field; return self for chaining."""
        p = prefix
        checks.positive32(f"{p}lr", self.lr)
        checks.integer(f"{p}batch_size", self.batch_size, 1)
        checks.integer(f"{p}replay_size", self.replay_size, 1)
        checks.require(
            f"{p}batch_size",
            self.batch_size,
            self.batch_size <= self.replay_size,
            f"must be <= replay_size={self.replay_size}",
        )
        checks.within(f"{p}gamma", self.gamma, 0.0, 1.0)
        checks.finite(f"{p}tau", self.tau)
        checks.require(f"{p}tau", self.tau, 0.0 < self.tau <= 1.0, "must be in (0, 1]")
        checks.widths(f"{p}hidden_sizes", self.hidden_sizes)
        checks.integer(f"{p}learning_starts", self.learning_starts, 0)
        checks.require(  # the warm-up's random transitions would be overwritten before use
            f"{p}learning_starts",
            self.learning_starts,
            self.learning_starts <= self.replay_size,
            f"must be <= replay_size={self.replay_size}",
        )
        checks.integer(f"{p}updates_per_step", self.updates_per_step, 1)
        checks.integer(f"{p}n_step", self.n_step, 1, MAX_N_STEP)
        checks.within(f"{p}policy_average", self.policy_average, 0.0, 1.0)
        checks.choice(f"{p}backward", self.backward, ("manual", "autograd"))
        checks.integer(f"{p}frame_stack", self.frame_stack, 1, MAX_FRAME_STACK)
        checks.integer(f"{p}augment_shift", self.augment_shift, 0, MAX_SHIFT)
        checks.integer(f"{p}feature_dim", self.feature_dim, 1, MAX_FEATURES)
        checks.finite(f"{p}encoder_tau", self.encoder_tau)
        checks.require(
            f"{p}encoder_tau", self.encoder_tau, 0.0 < self.encoder_tau <= 1.0, "must be in (0, 1]"
        )
        checks.choice(f"{p}encoder_activation", self.encoder_activation, tuple(ACTIVATIONS))
        return self


# The pixel fields' values that a state observation takes (anything else needs env.obs=pixels).
PIXELS_ONLY = {"frame_stack": 1, "augment_shift": 0}


@dataclass
class SACConfig(OffPolicyConfig):
    """SAC with twin critics and automatic entropy tuning (Haarnoja et al. 2018)."""

    autotune: bool = True
    """Learn alpha so the entropy tracks target_entropy (flag); False keeps alpha_init."""
    alpha_init: float = 1.0
    """Entropy temperature at the start (reward units per nat of entropy); log alpha = 0."""
    alpha_lr: float | None = None
    """Adam learning rate of log alpha (per optimizer step); None = lr."""
    target_entropy: float | None = None
    """Entropy the tuning aims for (nats); None = -dim(A), the paper's heuristic."""
    log_std_min: float = -20.0
    """Lower clamp of the Gaussian's log standard deviation (log of pre-tanh action units)."""
    log_std_max: float = 2.0
    """Upper clamp of the Gaussian's log standard deviation (log of pre-tanh action units)."""
    kind: str = "sac"
    """The agent it configures (set by agent=sac): a saved config names its agent by it."""

    def validate(self, prefix: str = "") -> SACConfig:
        super().validate(prefix)
        p = prefix
        checks.require(
            f"{p}autotune", self.autotune, isinstance(self.autotune, bool), "must be a bool"
        )
        # alpha weighs entropy (nats) against reward; past these bounds the entropy term, not
        # the task, is the loss, and alpha's own loss overflows float32 within a few updates
        checks.positive(f"{p}alpha_init", self.alpha_init, ALPHA_MAX)
        if self.alpha_lr is not None:
            checks.positive32(f"{p}alpha_lr", self.alpha_lr)
        if self.target_entropy is not None:
            checks.within(
                f"{p}target_entropy",
                self.target_entropy,
                -TARGET_ENTROPY_BOUND,
                TARGET_ENTROPY_BOUND,
            )
        for name in ("log_std_min", "log_std_max"):  # the variance, exp(2 log std), in float32
            checks.within(f"{p}{name}", getattr(self, name), -LOG_STD_BOUND, LOG_STD_BOUND)
        checks.require(
            f"{p}log_std_max",
            self.log_std_max,
            self.log_std_max > self.log_std_min,
            f"must be > log_std_min={self.log_std_min!r}",
        )
        return self


@dataclass
class TD3Config(OffPolicyConfig):
    """TD3 (Fujimoto et al. 2018). The paper used lr 1e-3, batch 100 and 400-300 units; the
    inherited defaults (3e-4, 256, 256-256) are the authors' later code's."""

    policy_noise: float = 0.2
    """Std of the Gaussian noise on the target policy's action (action units); 0.2."""
    noise_clip: float = 0.5
    """The target policy noise is clipped to +-noise_clip (action units); 0.5."""
    policy_delay: int = 2
    """Critic updates per actor and target update (updates); 2."""
    exploration_noise: float = 0.1
    """Std of the Gaussian noise added to the actor when acting (action units); 0.1."""
    kind: str = "td3"
    """The agent it configures (set by agent=td3): a saved config names its agent by it."""

    def validate(self, prefix: str = "") -> TD3Config:
        super().validate(prefix)
        p = prefix
        for name in ("policy_noise", "noise_clip", "exploration_noise"):
            checks.within(f"{p}{name}", getattr(self, name), 0.0, ACTION_WIDTH)
        checks.integer(f"{p}policy_delay", self.policy_delay, 1)
        return self
