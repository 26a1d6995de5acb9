"""The agent's hyperparameters. Defaults are the report's (section 3.b) / the original's."""

from __future__ import annotations

from dataclasses import dataclass

OPTIMIZERS = ("RMSprop", "Adam")
GRAD_CLIPS = ("value", "norm", "none")


@dataclass
class AgentConfig:
    """Everything the DQN agent needs to know; nothing about the environment."""

    optimizer: str = "RMSprop"
    """Optimizer name: "RMSprop" | "Adam" (PyTorch defaults otherwise)."""
    lr: float = 0.01
    """Learning rate (per optimizer step)."""
    replay_memory: int = 10000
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
    allow_random: bool = True
    """Take random actions at all; False = always greedy (the original's ALLOW_RANDOM)."""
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
    scale_input: bool = True
    """Divide pixels by 255; False feeds 0-255 as the original did."""
    learning_starts: int = 0
    """Agent steps before the first update (agent steps); learning also waits for one batch."""

    def validate(self) -> AgentConfig:
        """Raise ValueError naming the first bad field; return self for chaining."""
        positive = {
            "lr": self.lr,
            "replay_memory": self.replay_memory,
            "batch_size": self.batch_size,
            "eps_decay": self.eps_decay,
            "lstm_size": self.lstm_size,
            "seq_len": self.seq_len,
        }
        for name, value in positive.items():
            if not value > 0:  # also rejects NaN
                raise ValueError(f"AgentConfig.{name} must be > 0, got {value!r}")
        for name in ("gamma", "eps_start", "eps_end"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"AgentConfig.{name} must be in [0, 1], got {value!r}")
        if self.optimizer not in OPTIMIZERS:
            raise ValueError(
                f"AgentConfig.optimizer must be one of {OPTIMIZERS}, got {self.optimizer!r}"
            )
        if self.grad_clip not in GRAD_CLIPS:
            raise ValueError(
                f"AgentConfig.grad_clip must be one of {GRAD_CLIPS}, got {self.grad_clip!r}"
            )
        if self.grad_clip != "none" and not self.grad_clip_value > 0:
            raise ValueError(
                f"AgentConfig.grad_clip_value must be > 0, got {self.grad_clip_value!r}"
            )
        for name in ("target_update", "learning_starts"):
            value = getattr(self, name)
            if value < 0:
                raise ValueError(f"AgentConfig.{name} must be >= 0, got {value!r}")
        if self.batch_size > self.replay_memory:
            raise ValueError(
                f"AgentConfig.batch_size ({self.batch_size}) must not exceed "
                f"replay_memory ({self.replay_memory})"
            )
        return self
