"""Proportional prioritized replay: a numpy sum-tree over the replay's frame slots.

A slot's leaf holds priority^α while its transition is valid and 0 otherwise, so sampling from
the tree only ever returns valid transitions. New transitions enter at the largest priority
seen so far, so each is likely to be replayed at least once before its TD error is known.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from pixelreach.rl.replay import ReplayMemory


class SumTree:
    """Binary tree of sums over ``size`` non-negative leaves; vectorised updates and lookups.

    Every inner node is always recomputed as left + right from its children, so the tree is a
    deterministic function of its leaves (a rebuilt tree equals an incrementally updated one).
    """

    def __init__(self, size: int) -> None:
        self.size = int(size)
        self.depth = max(1, int(np.ceil(np.log2(self.size))))
        self.first_leaf = 1 << self.depth  # node 1 is the root; node i has children 2i, 2i+1
        self.nodes = np.zeros(2 * self.first_leaf)

    @property
    def total(self) -> float:
        return float(self.nodes[1])

    def get(self, leaves: np.ndarray) -> np.ndarray:
        return self.nodes[self.first_leaf + np.asarray(leaves)]

    @property
    def leaves(self) -> np.ndarray:
        return self.nodes[self.first_leaf : self.first_leaf + self.size]

    def set(self, leaves: np.ndarray, values: np.ndarray) -> None:
        """Assign leaves (for a repeated leaf the last value wins) and refresh their ancestors."""
        leaves = np.asarray(leaves, dtype=np.int64).ravel()
        values = np.broadcast_to(np.asarray(values, dtype=np.float64), leaves.shape)
        if leaves.size == 0:
            return
        # np.unique of the reversed order keeps each leaf's last assignment.
        uniq, last = np.unique(leaves[::-1], return_index=True)
        node = self.first_leaf + uniq
        self.nodes[node] = values[::-1][last]
        for _ in range(self.depth):
            node = np.unique(node // 2)
            self.nodes[node] = self.nodes[2 * node] + self.nodes[2 * node + 1]

    def find(self, mass: np.ndarray) -> np.ndarray:
        """The leaf whose cumulative-sum interval holds each value of ``mass`` in [0, total)."""
        node = np.ones(len(mass), dtype=np.int64)
        mass = np.asarray(mass, dtype=np.float64).copy()
        for _ in range(self.depth):
            left = 2 * node
            left_sum = self.nodes[left]
            right = mass >= left_sum
            mass = np.where(right, mass - left_sum, mass)
            node = np.where(right, left + 1, left)
        return node - self.first_leaf


class PrioritizedReplay(ReplayMemory):
    """ReplayMemory whose transitions are drawn with probability p_i^α / Σ_j p_j^α."""

    def __init__(
        self,
        capacity: int,
        obs_shape: tuple[int, ...],
        rng: np.random.Generator,
        alpha: float,
        eps: float = 1e-6,
        extra_slots: int | None = None,
        dtype: np.dtype | type = np.uint8,
    ) -> None:
        super().__init__(capacity, obs_shape, rng, extra_slots, dtype)
        self.alpha = float(alpha)
        self.eps = float(eps)
        self.tree = SumTree(self.n_slots)
        self.max_priority = 1.0  # largest |TD error| + eps seen (before the exponent α)

    def _moved(self, src: np.ndarray, dst: np.ndarray) -> None:
        """The ring grew (ReplayMemory._grow): each leaf follows its slot."""
        leaves = np.zeros(self.n_slots)
        leaves[dst] = self.tree.leaves[src]
        self.tree = SumTree(self.n_slots)
        self.tree.set(np.arange(self.n_slots), leaves)

    def _drop_invalid(self, slots: np.ndarray) -> None:
        slots = np.unique(np.asarray(slots, dtype=np.int64) % self.n_slots)
        self.tree.set(slots, np.where(self.valid[slots], self.tree.get(slots), 0.0))

    def add_first(self, obs: np.ndarray) -> None:
        overwritten = self._written % self.n_slots
        super().add_first(obs)
        self._drop_invalid(np.array([overwritten]))

    def add(
        self,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        written, evicted = self._written, self._evicted
        super().add(action, reward, next_obs, terminated, truncated)
        new = (written - 1) % self.n_slots
        self.tree.set(np.array([new]), self.max_priority**self.alpha)
        # Slots whose validity the base class may have cleared: the one next_obs overwrote and
        # the evicted ones, a contiguous run of frame numbers (see ReplayMemory.add).
        gone = np.arange(max(evicted, self._written - self.n_slots), self._evicted)
        self._drop_invalid(np.concatenate([[new, written], gone]))

    def sample_prioritized(self, batch: int, beta: float) -> tuple[np.ndarray, np.ndarray]:
        """(slots, importance weights) of ``batch`` stratified draws (with replacement);
        weights (N·P(i))^-β divided by the batch's largest, so the largest is 1."""
        if len(self) < batch:
            raise ValueError(f"cannot sample {batch} transitions from {len(self)}")
        total = self.tree.total
        mass = (np.arange(batch) + self.rng.random(batch)) * (total / batch)
        slots = self.tree.find(np.minimum(mass, np.nextafter(total, 0)))
        prob = self.tree.get(slots) / total
        if not np.all(prob > 0):  # float rounding at a boundary; cannot normally happen
            raise RuntimeError("prioritized replay drew a transition with zero priority")
        weight = (len(self) * prob) ** -beta
        return slots, (weight / weight.max()).astype(np.float32)

    def update_priorities(self, slots: np.ndarray, td_error: np.ndarray) -> None:
        """Priorities |TD error| + eps for the slots just learned from."""
        priority = np.abs(np.asarray(td_error, dtype=np.float64)) + self.eps
        self.max_priority = max(self.max_priority, float(priority.max()))
        self.tree.set(slots, priority**self.alpha)
        self._drop_invalid(slots)  # a no-op unless called after more adds

    def state_dict(self) -> dict[str, Any]:
        state = super().state_dict()
        state["priorities"] = torch.from_numpy(self.tree.leaves.copy())
        state["max_priority"] = self.max_priority
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        super().load_state_dict(state)
        # A uniform replay's state (prioritized switched on at resume) starts every valid
        # transition at priority 1.
        leaves = state.get("priorities")
        leaves = self.valid.astype(np.float64) if leaves is None else leaves.numpy()
        self.tree.set(np.arange(self.n_slots), leaves)
        self.max_priority = float(state.get("max_priority", 1.0))
