"""The averaged policy greedy episodes act with (``agent.policy_average``): Polyak-averaged
copies of the actor and, from pixels, of the encoder it reads.

An off-policy actor keeps moving while its critic learns, and a greedy policy read at one
update can land anywhere in that motion: reach_sac_pixels' held-out reach swung by up to 0.3
between evaluations 50 episodes apart. An average over the last ~1/tau updates evaluates where
the actor has been heading instead of where it stands. The encoder is averaged with it at the
same rate, so the averaged actor reads features of the same age as those it was trained on.
Training never reads either copy: a run with an average trains exactly as one without.
"""

from __future__ import annotations

import copy

from torch import nn

from pixelreach.rl import polyak_update


class PolicyAverage:
    """Averaged copies of ``actor`` (and ``encoder``), following them by ``tau`` per update."""

    def __init__(self, actor: nn.Module, encoder: nn.Module | None, tau: float) -> None:
        self.tau = float(tau)
        self.actor = copy.deepcopy(actor).requires_grad_(False)
        self.encoder = None if encoder is None else copy.deepcopy(encoder).requires_grad_(False)
        self._follows = [(self.actor, actor)]
        if encoder is not None:
            self._follows.append((self.encoder, encoder))

    def modules(self) -> dict[str, nn.Module]:
        nets = {"actor_average": self.actor}
        return nets | ({"encoder_average": self.encoder} if self.encoder is not None else {})

    def update(self) -> None:
        for average, online in self._follows:
            polyak_update(average, online, self.tau)
