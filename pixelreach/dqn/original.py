"""agent=dqn_original: the Udacity project's DQN, bugs and all, as a subclass of the fixed one.

Each of the original's choices and bugs is a switch of OriginalConfig, all on by default (with
the DQN's other defaults: value clipping, no target net, this is the agent that produced the
report's numbers). Each switch overrides one hook of DQNAgent or TDLoss, so the fixed DQN has
no branch for any of them:

- allow_random, lstm_greedy_only: acting (``_explores``, ``forward_on_random``), and the
  LSTM's training on single transitions (``on_sequences``);
- bn_train_acting: the acting network's mode (``_acting_net``);
- lazy_head: the network builder (``_build_online``);
- late_transitions: the transition feed (``feed``, original_parts.LateTransitions);
- bootstrap_terminal: the target mask (``_terminated``);
- scale_input: the network input (``input``).

original_accuracy scores its runs by the original's cumulative printout (``headline``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from pixelreach import checks
from pixelreach.agent import register
from pixelreach.dqn import build
from pixelreach.dqn.agent import DQNAgent
from pixelreach.dqn.config import QUIRKS, DQNConfig, with_renamed_keys
from pixelreach.dqn.loss import TDLoss
from pixelreach.dqn.network import QNetwork
from pixelreach.dqn.original_parts import LateTransitions, init_like_torch_0_3
from pixelreach.rl.frames import to_input

SWITCHES = ("allow_random", "scale_input", "original_accuracy", *QUIRKS)
# Components the original never had, so no quirk is combined with them.
COMPONENTS = {
    "frame_stack": lambda c: c.frame_stack != 1,
    "n_step": lambda c: c.n_step != 1,
    "dueling": lambda c: c.dueling,
    "augment_shift": lambda c: c.augment_shift != 0,
    "prioritized": lambda c: c.prioritized,
}


@dataclass
class OriginalConfig(DQNConfig):
    """The DQN's hyperparameters and the original agent's switches, all the original's."""

    kind: str = "dqn_original"
    allow_random: bool = True
    """Take random actions at all; False = always greedy (the original's ALLOW_RANDOM)."""
    scale_input: bool = False
    """Divide pixels by 255; False feeds 0-255 as the original did."""
    lazy_head: bool = True
    """Never train the head (and LSTM): kept out of the optimizer and given PyTorch 0.3's init,
    as the original built them in the first forward(), after the optimizer."""
    late_transitions: bool = True
    """Store the original's tuples: (s_{t-1}, a_t, s_t, r_t) from an episode's 3rd step on, and
    a terminated step's tuple twice (the second copy is the one marked terminated)."""
    bootstrap_terminal: bool = True
    """Bootstrap every target, terminated ones too: r + gamma max_a Q(s', a) (the original)."""
    bn_train_acting: bool = True
    """Act with BatchNorm in train mode: statistics of the single frame, running stats updated
    (the original; needs a last conv map larger than 1x1, i.e. frames of at least 37x37)."""
    lstm_greedy_only: bool = True
    """With use_lstm, the original's LSTM: the acting state advances on greedy steps only, and
    each update replays single transitions from a zero state (no sequences)."""
    original_accuracy: bool = True
    """Score runs as the original's printout did: cumulative accuracy, a win being a final
    reward >= REWARD_WIN (env.reward_k); results.json always has both (accuracy_original)."""

    def validate(self, prefix: str = "") -> OriginalConfig:
        super().validate(prefix)
        p = prefix
        for name in SWITCHES:  # a string "false" would switch it on
            value = getattr(self, name)
            checks.require(f"{p}{name}", value, isinstance(value, bool), "must be a bool")
        checks.require(
            f"{p}bn_train_acting",
            self.bn_train_acting,
            not self.bn_train_acting or self.batch_norm,
            "needs agent.batch_norm=true",
        )
        quirk = next((name for name in QUIRKS if getattr(self, name)), None)
        component = next((name for name, on in COMPONENTS.items() if on(self)), None)
        checks.require(
            f"{p}{quirk}",
            True,
            not (quirk and component),
            f"(an original quirk) is not combined with {p}{component}",
        )
        return self


class OriginalTDLoss(TDLoss):
    """TDLoss with the original's input scale, target mask and LSTM training."""

    def __init__(self, online, target, cfg: OriginalConfig, device: torch.device) -> None:
        super().__init__(online, target, cfg, device)
        # The original's LSTM trained on single transitions, each from a zero state.
        self.on_sequences = cfg.use_lstm and not cfg.lstm_greedy_only

    def input(self, frames: np.ndarray) -> torch.Tensor:
        return to_input(frames, self.device, self.cfg.scale_input)

    def _terminated(self, batch: dict[str, np.ndarray]) -> torch.Tensor:
        terminated = super()._terminated(batch)
        return torch.zeros_like(terminated) if self.cfg.bootstrap_terminal else terminated


@register("dqn_original")
class OriginalDQNAgent(DQNAgent):
    """DQNAgent with the original agent's switches (OriginalConfig)."""

    config_cls = OriginalConfig
    loss_cls = OriginalTDLoss
    observations = ("pixels",)  # the original's camera frames; its BatchNorm quirk needs them
    cfg: OriginalConfig

    def __init__(self, obs_space, action_space, cfg: OriginalConfig | None = None, **kw) -> None:
        super().__init__(obs_space, action_space, cfg or OriginalConfig(), **kw)
        c = self.cfg
        self.forward_on_random = c.use_lstm and not c.lstm_greedy_only
        self._late = LateTransitions(self.replay) if c.late_transitions else None
        if self._late is not None:
            self.feed = self._late

    def _build_online(self, shape: tuple[int, ...]) -> torch.nn.Module:
        lazy = self.cfg.lazy_head
        net = build.online_network(
            self.cfg, shape, self.n_actions, self.seed, self._freeze_head if lazy else None
        )
        # Train-mode BatchNorm needs more than one value per channel; at batch 1 that is the
        # last conv map's area.
        if self.cfg.bn_train_acting and net.feature_size <= net.trunk.conv3.out_channels:
            raise ValueError(
                f"OriginalConfig.bn_train_acting needs a last conv map larger than 1x1 (frames "
                f"of at least 37x37), got {shape[0]}x{shape[1]} frames"
            )
        return net

    @staticmethod
    def _freeze_head(net: QNetwork) -> None:
        """lazy_head: the head and LSTM with PyTorch 0.3's init, outside the optimizer."""
        for lazy in (net.head, net.lstm):
            if lazy is not None:
                init_like_torch_0_3(lazy)
                lazy.requires_grad_(False)

    @property
    def epsilon(self) -> float:
        return super().epsilon if self.cfg.allow_random else 0.0

    def _explores(self) -> bool:
        if self.cfg.allow_random:
            return super()._explores()
        self.steps += 1  # always greedy: no draw
        return False

    def _acting_net(self, greedy: bool) -> torch.nn.Module:
        net = super()._acting_net(greedy)
        if self.cfg.bn_train_acting:  # each frame normalised by its own statistics
            net.train()
        return net

    @classmethod
    def check_env(cls, cfg: OriginalConfig, env: Any) -> None:
        pixels = env.obs == "pixels"
        checks.require(
            "agent.bn_train_acting",
            cfg.bn_train_acting,
            pixels or not cfg.bn_train_acting,
            "needs env.obs=pixels",
        )
        super().check_env(cfg, env)

    @classmethod
    def divergence_causes(cls, cfg: OriginalConfig, env: Any) -> list[str]:
        causes = super().divergence_causes(cfg, env)
        if not cfg.scale_input and env.obs == "pixels":  # a state is never scaled
            causes.append("the network sees 0-255 pixels (agent.scale_input=false)")
        return causes

    @classmethod
    def headline(cls, cfg: OriginalConfig) -> str:
        return "accuracy_original" if cfg.original_accuracy else super().headline(cfg)

    @classmethod
    def saved_config(cls, saved: dict[str, Any]) -> dict[str, Any]:
        return with_renamed_keys(saved)  # its own keys, not the DQN's leftovers

    def state_dict(self) -> dict[str, Any]:
        state = super().state_dict()
        if self._late is not None:
            state["late"] = self._late.state_dict()
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        super().load_state_dict(state)
        if self._late is not None:
            self._late.load_state_dict(state["late"])
