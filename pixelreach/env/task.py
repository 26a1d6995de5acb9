"""The tasks: where the target is, when an episode ends, and what each step earns.

``TubeTouch`` is the original project's: touch the tube with an allowed part of the arm, without
grounding the gripper, within ``max_steps``. Its tube stands still at target_x, is drawn per
episode along x (``target_randomize``), slides back and forth (``target_speed``) or stands
anywhere in an annulus around the base (``target_placement="annulus"``). ``PointReach``
(point_reach.py) is the lesson's. A new task is a subclass of ``Task`` decorated with
``@TASKS.register("<name>")``, in any file.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from pixelreach import checks
from pixelreach.env import placement
from pixelreach.env.objective import classify, win_links
from pixelreach.env.placement import Span
from pixelreach.env.registry import TASKS
from pixelreach.env.rewards import TABLE1, TERMINAL, Reward, action_penalty
from pixelreach.sim import Touch, World, box_distance

if TYPE_CHECKING:
    from pixelreach.env.config import EnvConfig


class Task:
    """What every task shares: the curriculum level, the evaluation placements, the target's
    motion hook and the optional action penalty. Subclasses set ``spans`` (the drawn
    coordinates, empty for a fixed target) and implement place/target/distance/outcome/_reward."""

    uses_tube = True  # the world builds the tube for this task
    terminal = TERMINAL  # outcomes that end an episode (terminated); the rest run to max_steps
    win_links: frozenset[str] = frozenset()
    stop_links: frozenset[str] = frozenset()  # contacts that end a move
    stop_on_ground = True  # a ground contact ends a move (and, as an outcome, the episode)

    @classmethod
    def check_config(cls, cfg: EnvConfig, p: str) -> None:
        """Refuse (checks.ConfigError) settings this task cannot run with; ``p`` prefixes keys."""
        return None

    def __init__(self, world: World, cfg: EnvConfig):
        self.world, self.arm, self.cfg = world, world.arm, cfg
        self.level = 1.0
        self.spans: tuple[Span, ...] = ()

    # -- curriculum and evaluation (driven by the training side) --------------------------------
    def set_difficulty(self, level: float) -> None:
        """Shrink every drawn range to ``level`` (0..1) of its width about its centre, from the
        next reset on (1 = the configured ranges; a fixed target is unaffected)."""
        checks.within("difficulty", level, 0.0, 1.0)
        self.level = float(level)

    def evaluation_placements(
        self, n: int, seed: int = 0, level: float = 1.0
    ) -> list[dict[str, Any]]:
        """``n`` reset-options dicts spanning the task's range (``level`` of it about its centre,
        as set_difficulty shrinks it; 1 = the full range), its edges included (see
        placement.grid), in an order shuffled by their own RNG from ``seed`` so that any prefix
        is spread out; the env's np_random is never touched."""
        checks.integer("n", n, 1)
        checks.within("level", level, 0.0, 1.0)
        options = self._grid(n, level)
        order = np.random.default_rng(seed).permutation(n)
        return [dict(options[i]) for i in order]

    def _grid(self, n: int, level: float) -> list[dict[str, Any]]:
        return placement.grid(self.spans, n, level)

    def check_placement(self, options: dict[str, Any], p: str = "options.") -> None:
        """Refuse (checks.ConfigError) reset options this task would not play as written: a key
        it does not read (another task's, another placement's), or a value that is not a finite
        number within the robot's reach; ``p`` prefixes keys. None leaves a coordinate drawn."""
        schema = {**self.placement_schema(options), "angles": self._check_angles}
        for key, value in options.items():
            checks.require(
                f"{p}{key}",
                value,
                key in schema,
                f"is not a placement key of {self.describe()}: it takes {', '.join(schema)}",
            )
            if value is not None:
                schema[key](f"{p}{key}", value)

    def placement_schema(self, options: dict[str, Any]) -> dict[str, Any]:
        """The option keys this task's ``place`` reads, each with its check(key, value) (a
        check may read the other options: a tilt's reach depends on the radius)."""
        return {}

    def describe(self) -> str:
        return f"env.task={self.cfg.task}"

    def _check_angles(self, key: str, value) -> None:
        lower, upper = self.arm.lower.tolist(), self.arm.upper.tolist()
        ok = isinstance(value, (list, tuple, np.ndarray)) and len(value) == len(lower)
        ok = ok and all(placement.is_number(v) for v in value)
        ok = ok and all(lo <= v <= hi for v, lo, hi in zip(value, lower, upper, strict=True))
        limits = ", ".join(f"[{lo:g}, {hi:g}]" for lo, hi in zip(lower, upper, strict=True))
        shown = value.tolist() if isinstance(value, np.ndarray) else value
        checks.require(key, shown, ok, f"must be {len(lower)} joint angles within {limits} rad")

    def advance(self) -> None:
        """Move the target through one agent step (before the arm moves); still by default."""

    # -- one step's reward ----------------------------------------------------------------------
    def reward(
        self, outcome: str | None, distance: float, step: int, effort: float, touch: Touch
    ) -> tuple[float, dict]:
        """The task's reward and its terms, plus the "action" term -action_penalty * effort;
        ``touch``: what the step's move ran into."""
        reward, terms = self._reward(outcome, distance, step, touch)
        if self.cfg.action_penalty:
            terms = {**terms, "action": action_penalty(self.cfg.action_penalty, effort)}
            reward = float(sum(terms.values()))
        return reward, terms

    def _reward(self, outcome, distance, step, touch) -> tuple[float, dict]:
        raise NotImplementedError


@TASKS.register("tube")
class TubeTouch(Task):
    def __init__(self, world: World, cfg: EnvConfig):
        super().__init__(world, cfg)
        self.win_links = frozenset(cfg.win_links or win_links(cfg.objective, self.arm.robot))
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
            loss=cfg.reward_loss,
            scale=cfg.reward_scale,
            offset=cfg.reward_offset,
        )
        self.annulus = cfg.target_placement == "annulus"
        self.travel = cfg.target_speed * cfg.step_seconds  # metres per agent step
        if self.annulus:
            self.spans = (
                Span("target_radius", *cfg.target_radius_range, radial=True),
                Span("target_angle", *cfg.target_angle_range),
            )
        elif cfg.target_randomize or self.travel > 0:
            self.spans = (Span("target_x", *cfg.target_x_range),)
        self.direction = 1  # the moving tube's, along x
        self.bounds = tuple(cfg.target_x_range)  # this episode's sliding range

    def place(self, rng: np.random.Generator, options: dict[str, Any]) -> None:
        """Stand the tube for a new episode: the options' coordinates, draws for the others, or
        the fixed target_x. A moving tube also takes ``options["target_direction"]`` (+1/-1)."""
        if not self.spans:
            x = options.get("target_x")
            self.world.place_tube(self.cfg.target_x if x is None else x)
            return
        drawn = placement.draw(self.spans, rng, options, self.level)
        if self.annulus:
            r, a = drawn["target_radius"], drawn["target_angle"]
            self.world.place_tube(r * math.cos(a), r * math.sin(a))
            return
        self.world.place_tube(drawn["target_x"])
        if self.travel > 0:
            given = options.get("target_direction")
            self.direction = (1 if rng.random() < 0.5 else -1) if given is None else int(given)
            self.bounds = self.spans[0].scaled(self.level)

    def placement_schema(self, options: dict[str, Any]) -> dict[str, Any]:
        low, high = self.arm.robot.tube_reach
        reach = f"is outside the arm's reach: must be in [{low}, {high}] m"

        def radius(key: str, value) -> None:
            checks.finite(key, value)
            checks.require(key, value, low <= value <= high, reach)

        if self.annulus:
            limit = self.cfg.base_limit

            def angle(key: str, value) -> None:
                checks.finite(key, value)
                bound = f"is outside the base's turn: must be in [{-limit}, {limit}] rad"
                checks.require(key, value, -limit <= value <= limit, bound)

            return {"target_radius": radius, "target_angle": angle}
        if self.travel > 0:

            def direction(key: str, value) -> None:
                whole = isinstance(value, int) and not isinstance(value, bool)
                checks.require(key, value, whole and value in (1, -1), "must be 1 or -1")

            return {"target_x": radius, "target_direction": direction}
        return {"target_x": radius}

    def describe(self) -> str:
        if not self.spans:
            return "env.task=tube with its fixed target_x (env.target_randomize=false)"
        moving = ", target_speed > 0" if self.travel > 0 else ""
        return f"env.task=tube with target_placement={self.cfg.target_placement}{moving}"

    def advance(self) -> None:
        if self.travel > 0:
            x, self.direction = placement.bounce(
                self.world.tube_x, self.direction, self.travel, *self.bounds
            )
            self.world.place_tube(x)

    def _grid(self, n: int, level: float) -> list[dict[str, Any]]:
        if not self.spans:
            return [{"target_x": self.cfg.target_x} for _ in range(n)]
        options = super()._grid(n, level)
        if self.travel > 0:  # both directions, alternating along the line
            for i, o in enumerate(options):
                o["target_direction"] = 1 if i % 2 == 0 else -1
        return options

    def target(self) -> tuple[float, float, float]:
        """The tube's centre (metres), what a state observation shows."""
        return (self.world.tube_x, self.world.tube_y, self.world.spec.length / 2)

    def reach_point(self) -> np.ndarray:
        """The centre of the probe's box (metres), where distance() measures from."""
        return self.arm.middle_aabb().mean(axis=0)

    def distance(self) -> float:
        """The probe's box to the tube's (metres), the original's BoxDistance."""
        return box_distance(self.arm.middle_aabb(), self.world.tube_aabb())

    def begin(self) -> float:
        distance = self.distance()
        self.reward_fn.reset(distance)
        return distance

    def outcome(self, touch: Touch, step: int, distance: float) -> str | None:
        """win | wrong_contact | ground | timeout, or None while the episode goes on."""
        outcome = classify(touch.links & self.stop_links, self.win_links)
        if outcome is None and touch.grounded:
            outcome = "ground"
        if outcome is None and step >= self.cfg.max_steps:
            outcome = "timeout"
        return outcome

    def _reward(
        self, outcome: str | None, distance: float, step: int, touch: Touch
    ) -> tuple[float, dict]:
        return self.reward_fn(
            outcome,
            distance,
            step,
            links=touch.links,
            probe_min_x=float(self.arm.middle_aabb()[0, 0]),
            tube_min_x=float(self.world.tube_aabb()[0, 0]),
        )

    def info(self) -> dict[str, Any]:
        return {
            "target_x": self.world.tube_x,
            "target": list(self.target()),
            "avg_delta": self.reward_fn.avg_delta,
        }

    def get_state(self) -> dict[str, Any]:
        return {
            "tube_x": self.world.tube_x,
            "tube_y": self.world.tube_y,
            "direction": self.direction,
            "bounds": list(self.bounds),
            "level": self.level,
            "reward": dict(vars(self.reward_fn)),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        self.world.place_tube(state["tube_x"], state.get("tube_y", 0.0))
        self.direction = int(state.get("direction", 1))
        self.bounds = tuple(state.get("bounds", self.cfg.target_x_range))
        self.level = float(state.get("level", 1.0))
        vars(self.reward_fn).update(state["reward"])
