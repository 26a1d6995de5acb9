"""The task: where the target is, when an episode ends, and what each step earns.

``TubeTouch`` is the original project's: touch the tube with an allowed part of the arm, without
grounding the gripper, within ``max_steps``. A new task is a class with the same methods.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pixelreach.env.config import EnvConfig
from pixelreach.env.objective import WIN_LINKS, classify
from pixelreach.env.rewards import TABLE1, Reward
from pixelreach.sim import Touch, World, box_distance


class TubeTouch:
    def __init__(self, world: World, cfg: EnvConfig):
        self.world, self.arm, self.cfg = world, world.arm, cfg
        self.win_links = frozenset(cfg.win_links or WIN_LINKS[cfg.objective])
        # contacts that end a move and an episode: every arm link, or only the winning ones
        self.stop_links = frozenset(self.arm.link_index) - {"world"}
        if cfg.wrong_contact == "ignore":
            self.stop_links = self.win_links
        table = TABLE1[cfg.objective]

        def pick(key: str) -> float:
            value = getattr(cfg, f"reward_{key}")
            return table[key] if value is None else value

        self.reward_fn = Reward(
            mode=cfg.reward,
            k=cfg.reward_k,
            max_steps=cfg.max_steps,
            gamma=cfg.gamma,
            alpha=pick("alpha"),
            epsilon=pick("epsilon"),
            alpha1=pick("alpha1"),
            beta=pick("beta"),
        )

    def place(self, rng: np.random.Generator, options: dict[str, Any]) -> None:
        """Stand the tube for a new episode: ``options["target_x"]``, a draw, or the fixed x."""
        x = options.get("target_x")
        if x is None:
            c = self.cfg
            x = rng.uniform(*c.target_x_range) if c.target_randomize else c.target_x
        self.world.place_tube(x)

    def target(self) -> tuple[float, float, float]:
        """The tube's centre (metres), what a state observation shows."""
        return (self.world.tube_x, 0.0, self.world.spec.length / 2)

    def distance(self, frame) -> float:
        """gripper_middle's box to the tube's (metres), the original's BoxDistance."""
        return box_distance(self.arm.middle_aabb(frame), self.world.tube_aabb())

    def begin(self, frame) -> float:
        distance = self.distance(frame)
        self.reward_fn.reset(distance)
        return distance

    def outcome(self, touch: Touch, step: int) -> str | None:
        """win | wrong_contact | ground | timeout, or None while the episode goes on."""
        outcome = classify(touch.links & self.stop_links, self.win_links)
        if outcome is None and touch.grounded:
            outcome = "ground"
        if outcome is None and step >= self.cfg.max_steps:
            outcome = "timeout"
        return outcome

    def reward(self, outcome: str | None, distance: float, step: int) -> tuple[float, dict]:
        return self.reward_fn(outcome, distance, step)

    def get_state(self) -> dict[str, Any]:
        return {"tube_x": self.world.tube_x, "reward": dict(vars(self.reward_fn))}

    def set_state(self, state: dict[str, Any]) -> None:
        self.world.place_tube(state["tube_x"])
        vars(self.reward_fn).update(state["reward"])
