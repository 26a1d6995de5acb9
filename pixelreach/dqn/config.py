"""The agent's hyperparameters. Defaults are the report's hyperparameters and the original
agent's choices, with its bugs fixed; agent=dqn_original (dqn/original.py) brings those back."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from pixelreach import checks

OPTIMIZERS = ("RMSprop", "Adam")
GRAD_CLIPS = ("value", "norm", "none")
# The original's bugs, one switch each of agent=dqn_original (dqn/original.py).
QUIRKS = (
    "lazy_head",
    "late_transitions",
    "bootstrap_terminal",
    "bn_train_acting",
    "lstm_greedy_only",
)
# Keys renamed on 2026-12-24 to the names SAC and TD3 use for the same ideas: old name -> the
# new one, how an old value reads as the new key, and what the refusal adds. The command line
# refuses an old name in one line naming the new one; a saved config's are carried over.
RENAMED: dict[str, tuple[str, Callable[[Any], Any], str]] = {
    "replay_memory": ("replay_size", lambda size: size, ""),
    "eval_ema": (
        "policy_average",
        lambda decay: 1.0 - decay if decay else 0.0,
        ", a Polyak weight per update: 1 - the old decay",
    ),
}


@dataclass
class DQNConfig:
    """Everything the DQN agent needs to know; nothing about the environment."""

    renamed: ClassVar[dict[str, tuple[str, Callable[[Any], Any], str]]] = RENAMED

    optimizer: str = "RMSprop"
    """Optimizer name: "RMSprop" | "Adam" (PyTorch defaults otherwise)."""
    lr: float = 0.01
    """Learning rate (per optimizer step)."""
    replay_size: int = 10000
    """Replay capacity (transitions)."""
    batch_size: int = 8
    """Transitions per update (sequences per update with use_lstm)."""
    gamma: float = 0.9
    """Discount factor per agent step (dimensionless, in [0, 1])."""
    eps_start: float = 0.9
    """Exploration probability at step 0 (probability)."""
    eps_end: float = 0.05
    """Asymptotic exploration probability (probability)."""
    eps_decay: float = 200
    """Time constant of the exponential epsilon decay (agent steps)."""
    use_lstm: bool = False
    """Recurrent head: LSTMCell after the conv trunk (the original's USE_LSTM)."""
    lstm_size: int = 32
    """LSTM hidden units (units)."""
    seq_len: int = 8
    """LSTM training sequence length (agent steps)."""
    grad_clip: str = "value"
    """"value": clamp each gradient element to ±grad_clip_value (the original);
    "norm": clip the global gradient norm to grad_clip_value; "none"."""
    grad_clip_value: float = 1.0
    """Clip threshold (gradient units)."""
    target_update: int = 0
    """Hard-sync period of a target network (updates); 0 = no target net (the original)."""
    double_dqn: bool = False
    """Double DQN: the online net picks the next action, the target net evaluates it."""
    learning_starts: int = 0
    """Agent steps before the first update (agent steps); learning also waits for one batch."""
    frame_stack: int = 1
    """Frames stacked as channels, oldest first (frames); 1 = off. The replay still stores each
    frame once; an episode's first frame is repeated to fill the stack. Not with use_lstm."""
    n_step: int = 1
    """Steps summed before bootstrapping (agent steps); 1 = one-step TD. Cut at episode ends:
    terminated stops bootstrapping, truncated bootstraps from the last frame. Not with use_lstm."""
    dueling: bool = False
    """Dueling head: Q = V + A - mean_a(A), a value and an advantage stream on the features."""
    augment_shift: int = 0
    """DrQ random shift of update batches, s and s' (pixels); 0 = off. Edge-padded by this many
    pixels and cropped back per sample; 3 at 64x64 is DrQ's 4 at 84x84. Not with use_lstm."""
    batch_norm: bool = True
    """BatchNorm after each conv (the original's network); False = conv + ReLU. BatchNorm
    learns from the batch's statistics and acts with running ones: at batch 8 the two differ."""
    prioritized: bool = False
    """Proportional prioritized replay with importance weights in the loss. Not with use_lstm."""
    per_alpha: float = 0.6
    """Priority exponent (dimensionless, in [0, 1]; 0 = uniform); used with prioritized."""
    per_beta: float = 0.4
    """Importance-weight exponent at step 0 (dimensionless, in [0, 1]); used with prioritized."""
    per_beta_steps: int = 100000
    """Agent steps over which beta anneals linearly to 1 (agent steps); used with prioritized."""
    per_eps: float = 1e-6
    """Added to |TD error| so no priority is zero (Q units); used with prioritized."""
    # Speed switches. channels_last is on: it computes bit for bit what the NCHW weights did
    # (tests/dqn/test_speed.py). The others change the update's rounding, so they are off and
    # the default agent's seeded results stay exactly the report's.
    channels_last: bool = True
    """Conv weights in channels_last memory format (a layout, no unit); the frames already are,
    so the convolutions run the same kernels minus a weight reorder per call."""
    fused_optimizer: bool = False
    """Adam's fused CPU/GPU kernel instead of the foreach one (a switch, no unit); Adam only."""
    bf16: bool = False
    """Run the update's forward passes under bfloat16 autocast (a switch, no unit); losses,
    targets and weights stay float32. Fast where the hardware has bfloat16 matrix units."""
    burn_in: int = 0
    """With use_lstm: the first burn_in steps of each training sequence only warm up the LSTM
    state, under no_grad and outside the loss (agent steps); 0 = off, must be < seq_len."""
    updates_per_step: int = 1
    """Gradient updates after each agent step once learning has started (updates per step):
    the replay ratio."""
    policy_average: float = 0.0
    """Polyak weight of the online network in each update of an averaged copy that greedy
    episodes act with (fraction per update; rl/average.py): 0.01 averages about 100 updates;
    0 = greedy episodes act with the online network. Training never reads the copy."""
    hidden_sizes: tuple[int, ...] = (256, 256)
    """env.obs=state only: widths of the MLP's hidden layers in place of the conv trunk
    (units); pixels ignore it."""
    kind: str = "dqn"
    """The agent it configures (set by agent=dqn): a saved config names its agent by it."""

    def validate(self, prefix: str = "") -> DQNConfig:
        """Raise ConfigError ``<prefix><key>=<value> <bound>`` for the first bad field (NaN and
        inf included); return self for chaining."""
        p = prefix
        checks.positive32(f"{p}lr", self.lr)
        checks.positive(f"{p}eps_decay", self.eps_decay)
        checks.positive32(f"{p}per_eps", self.per_eps)  # added to float32 TD errors
        for name in (
            "replay_size",
            "batch_size",
            "lstm_size",
            "seq_len",
            "frame_stack",
            "n_step",
            "per_beta_steps",
            "updates_per_step",
        ):
            checks.integer(f"{p}{name}", getattr(self, name), 1)
        for name in ("gamma", "eps_start", "eps_end", "per_alpha", "per_beta"):
            checks.within(f"{p}{name}", getattr(self, name), 0.0, 1.0)
        checks.within(f"{p}policy_average", self.policy_average, 0.0, 1.0)
        checks.require(
            f"{p}eps_end",
            self.eps_end,
            self.eps_end <= self.eps_start,
            f"must be <= {p}eps_start={self.eps_start!r} (epsilon decays from start to end)",
        )
        checks.choice(f"{p}optimizer", self.optimizer, OPTIMIZERS)
        checks.choice(f"{p}grad_clip", self.grad_clip, GRAD_CLIPS)
        if self.grad_clip != "none":
            checks.positive32(f"{p}grad_clip_value", self.grad_clip_value)
        else:
            checks.finite(f"{p}grad_clip_value", self.grad_clip_value)
        for name in ("target_update", "learning_starts", "augment_shift", "burn_in"):
            checks.integer(f"{p}{name}", getattr(self, name), 0)
        if self.use_lstm:  # these assume single transitions; sequences would need their own
            refused = {
                "frame_stack": self.frame_stack != 1,
                "n_step": self.n_step != 1,
                "augment_shift": self.augment_shift != 0,
                "prioritized": self.prioritized,
            }
            for name, on in refused.items():
                checks.require(
                    f"{p}{name}", getattr(self, name), not on, "is not supported with use_lstm"
                )
        for name in (*SPEED_SWITCHES, "dueling", "prioritized", "batch_norm"):
            value = getattr(self, name)
            # a string "false" would switch it on
            checks.require(f"{p}{name}", value, isinstance(value, bool), "must be a bool")
        checks.widths(f"{p}hidden_sizes", self.hidden_sizes)
        checks.require(
            f"{p}burn_in",
            self.burn_in,
            self.burn_in < self.seq_len,
            f"must be below agent.seq_len={self.seq_len}",
        )
        checks.require(
            f"{p}burn_in", self.burn_in, not self.burn_in or self.use_lstm, "needs use_lstm"
        )
        checks.require(
            f"{p}fused_optimizer",
            self.fused_optimizer,
            not self.fused_optimizer or self.optimizer == "Adam",
            "needs optimizer Adam",
        )
        for name in ("batch_size", "learning_starts"):  # a batch, the warm-up: within the replay
            checks.require(
                f"{p}{name}",
                getattr(self, name),
                getattr(self, name) <= self.replay_size,
                f"must not exceed {p}replay_size={self.replay_size}",
            )
        return self


# Switches that make the update cheaper without changing what it computes (up to rounding).
SPEED_SWITCHES = ("channels_last", "fused_optimizer", "bf16")


MIN_FRAME = 29  # pixels: three 5x5 stride-2 convolutions need at least this much


# What needs frames: a stack of frames, a shift within a frame, the conv trunk's LSTM. A state
# has its velocities already; these are refused on it, not ignored.
PIXELS_ONLY = {
    "frame_stack": lambda c: c.frame_stack != 1,
    "augment_shift": lambda c: c.augment_shift != 0,
    "use_lstm": lambda c: c.use_lstm,
}


def check_env(cfg: DQNConfig, env: Any) -> None:
    """The DQN's bounds that depend on the env's config too (its camera, its episode length,
    its observation), as ConfigError naming the key."""
    pixels = env.obs == "pixels"
    cam = env.camera
    for key in ("width", "height") if pixels else ():
        checks.require(
            f"env.camera.{key}",
            getattr(cam, key),
            getattr(cam, key) >= MIN_FRAME,
            f"must be >= {MIN_FRAME} pixels for the DQN's three convolutions",
        )
    for name, on in () if pixels else PIXELS_ONLY.items():
        checks.require(f"agent.{name}", getattr(cfg, name), not on(cfg), "needs env.obs=pixels")
    for name in ("seq_len", "n_step", "frame_stack"):  # a sequence, a return, a stack
        checks.within_episode(f"agent.{name}", getattr(cfg, name), env.max_steps)
    side = min(cam.width, cam.height)
    checks.require(
        "agent.augment_shift",
        cfg.augment_shift,
        cfg.augment_shift < side,
        f"must be below the frame's side, {side} pixels (a shift moves the frame within itself)",
    )


def divergence_causes(cfg: DQNConfig, env: Any) -> list[str]:
    """Settings likelier than the learning rate to make the DQN's loss non-finite."""
    causes = []
    if cfg.grad_clip == "none":
        causes.append("gradients are not clipped (agent.grad_clip=none)")
    return causes


def without_original_keys(saved: dict[str, Any]) -> dict[str, Any]:
    """A DQN config saved before the original agent had its own class, without the switches
    it then carried at their fixed values; ConfigError for one set to the original's."""
    fixed = {**dict.fromkeys(QUIRKS, False), "allow_random": True, "scale_input": True}
    kept = dict(saved)
    for name, value in fixed.items():
        if name in kept and kept.pop(name) != value:
            raise checks.ConfigError(
                f"agent.{name}={saved[name]!r} is agent=dqn_original's now: this run was saved "
                f"before it, as agent=dqn; start it again with agent=dqn_original"
            )
    return kept


def with_renamed_keys(saved: dict[str, Any]) -> dict[str, Any]:
    """A DQN config saved before RENAMED, in today's names (its old values converted)."""
    kept = dict(saved)
    for old, (new, convert, _) in RENAMED.items():
        if old in kept:
            kept[new] = convert(kept.pop(old))
    return kept
