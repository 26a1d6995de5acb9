"""The course page's own experiment: a tiny linear torque policy, hill-climbed on each reward.

    python -m pixelreach.lesson [--episodes 120] [--seeds 3] [--sigma 0.25] [--gap default]
                                [--modes sparse,shaped,...] [--out outputs/lesson.json]

The MDP is the lesson's: state = joint angles, velocities and the tube; action = joint torques
(PixelReachEnv(control="torque", obs="state")). The policy is the page's JS, plus damping:
torque / max_torque = W . (e1, e2, qdot1, qdot2), with e the angle errors to the pose that puts
the gripper's tip just inside the top of the tube (two-link IK from the observed tube). Hill
climbing, as on the page: perturb W by U(-sigma, sigma), keep it if the episode's return beat
the best so far. A win is the hand (gripper base, probe or fingers) touching the tube; any other
link touching it is a loss.

Per reward mode it prints the reach rate, final distance and max tip speed over the last 30
training episodes (the 30 candidate policies tried last, as the page's widget counts), then the
same 30 policies on the perturbed "real" arm (a sim-gap preset). The return is discounted with
the env's gamma (0.99), the gamma of the potential-based term, so that Ng et al.'s invariance
applies to what the climber maximises.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pixelreach.env import PixelReachEnv, simgap
from pixelreach.env.registry import REWARDS
from pixelreach.training.files import write_json

MODES = ("sparse", "shaped", "misshaped", "potential")  # the course page's four: the default
HAND = ("gripperbase", "gripper_middle", "gripper_left", "gripper_right")
WINDOW = 30  # the widget's "reach rate (last 30)"
# Two-link geometry in the arm's plane (pixelreach/sim/assets/arm.urdf), metres.
JOINT1_Z, LINK1, REACH2 = 0.30, 0.71, 0.795  # joint1 height, joint1->joint2, joint2->tip
INSET = 0.03  # aim the tip this far below the tube's top, so the arm arrives moving (metres)


def lesson_env(
    reward: str, sim_gap: str | None = None, max_steps: int = 50, gamma: float = 0.99
) -> PixelReachEnv:
    return PixelReachEnv(
        control="torque",
        obs="state",
        reward=reward,
        objective="gripper",
        win_links=HAND,
        max_steps=max_steps,
        gamma=gamma,
        sim_gap=sim_gap,
    )


def goal_pose(tube_x: float, tube_top: float) -> np.ndarray:
    """(joint1, joint2) that put the tip at (tube_x, tube_top - INSET), elbow toward +x."""
    dx, dz = tube_x, tube_top - INSET - JOINT1_Z
    cos2 = (dx * dx + dz * dz - LINK1**2 - REACH2**2) / (2 * LINK1 * REACH2)
    q2 = float(np.arccos(np.clip(cos2, -1.0, 1.0)))
    q1 = float(np.arctan2(dx, dz) - np.arctan2(REACH2 * np.sin(q2), LINK1 + REACH2 * np.cos(q2)))
    return np.array([q1, q2])


def features(obs: np.ndarray) -> np.ndarray:
    """(e1, e2, qdot1, qdot2): angle errors to the goal pose (rad) and joint velocities (rad/s)."""
    q, qdot, tube = obs[:2], obs[2:4], obs[4:]
    return np.concatenate([goal_pose(tube[0], 2.0 * tube[2]) - q, qdot])


@dataclass
class Episode:
    ret: float  # discounted return
    outcome: str
    final_distance: float  # metres
    max_tip_speed: float  # m/s
    length: int  # agent steps


def rollout(env: PixelReachEnv, w: np.ndarray, seed: int) -> Episode:
    obs, info = env.reset(seed=seed)
    ret, discount, speed, gamma = 0.0, 1.0, 0.0, env.reward_fn.gamma
    while True:
        obs, reward, terminated, truncated, info = env.step(w @ features(obs))
        ret += discount * reward
        discount *= gamma
        speed = max(speed, info["tip_speed"])
        if terminated or truncated:
            return Episode(ret, info["outcome"], info["distance"], speed, info["step"])


@dataclass
class Climb:
    """One hill-climbing run: every candidate's episode, the best weights and return."""

    episodes: list[Episode] = field(default_factory=list)
    candidates: list[np.ndarray] = field(default_factory=list)
    best_w: np.ndarray | None = None
    best_return: float = -np.inf
    first_return: float = 0.0


def hill_climb(env: PixelReachEnv, episodes: int, sigma: float, seed: int) -> Climb:
    rng = np.random.default_rng(seed)
    w = np.zeros((env.n_joints, 4))  # still: gravity compensation holds the arm where it is
    climb = Climb(best_w=w)
    climb.best_return = climb.first_return = rollout(env, w, seed).ret
    for k in range(episodes):
        cand = climb.best_w + rng.uniform(-1.0, 1.0, w.shape) * sigma
        ep = rollout(env, cand, seed + 1 + k)
        climb.episodes.append(ep)
        climb.candidates.append(cand)
        if ep.ret > climb.best_return:
            climb.best_w, climb.best_return = cand, ep.ret
    return climb


def summary(episodes: list[Episode]) -> dict:
    return {
        "reach_rate": float(np.mean([e.outcome == "win" for e in episodes])),
        "final_distance": float(np.mean([e.final_distance for e in episodes])),
        "max_tip_speed": float(np.mean([e.max_tip_speed for e in episodes])),
        "length": float(np.mean([e.length for e in episodes])),
        "outcomes": {
            o: sum(e.outcome == o for e in episodes) for o in sorted({e.outcome for e in episodes})
        },
    }


def run_seed(mode: str, episodes: int, sigma: float, seed: int, gap: str, max_steps: int) -> dict:
    """Climb on the clean arm, then replay the last 30 candidates and the best W on ``gap``."""
    env = lesson_env(mode, max_steps=max_steps)
    try:
        climb = hill_climb(env, episodes, sigma, seed)
        best = rollout(env, climb.best_w, seed)
    finally:
        env.close()
    real = lesson_env(mode, sim_gap=gap, max_steps=max_steps)
    try:
        on_gap = [
            rollout(real, w, seed + 10_000 + i) for i, w in enumerate(climb.candidates[-WINDOW:])
        ]
        best_on_gap = rollout(real, climb.best_w, seed)
    finally:
        real.close()
    wins = [e.outcome == "win" for e in climb.episodes]
    return {
        "seed": seed,
        "first_return": climb.first_return,
        "best_return": climb.best_return,
        "first_reach_episode": wins.index(True) + 1 if any(wins) else None,
        "first30": summary(climb.episodes[:WINDOW]),
        "last30": summary(climb.episodes[-WINDOW:]),
        "gap_last30": summary(on_gap),
        "best": vars(best),
        "best_on_gap": vars(best_on_gap),
        "best_w": climb.best_w.round(4).tolist(),
    }


def run_mode(
    mode: str, episodes: int, sigma: float, seeds: list[int], gap: str, max_steps: int
) -> dict:
    """One row: the per-seed runs and their means (windows pooled over the seeds)."""
    runs = [run_seed(mode, episodes, sigma, s, gap, max_steps) for s in seeds]

    def mean(path: str) -> float:
        group, key = path.split(".")
        return float(np.mean([r[group][key] for r in runs]))

    keys = [k for _, k, _ in COLUMNS if k and "." in k] + ["best.length", "best_on_gap.length"]
    return {
        "mode": mode,
        **{k: mean(k) for k in keys},
        "best_reach_rate": float(np.mean([r["best"]["outcome"] == "win" for r in runs])),
        "best_on_gap_reach_rate": float(
            np.mean([r["best_on_gap"]["outcome"] == "win" for r in runs])
        ),
        "first_return": float(np.mean([r["first_return"] for r in runs])),
        "best_return": float(np.mean([r["best_return"] for r in runs])),
        "runs": runs,
    }


COLUMNS = (  # (heading, row key, format): clean arm, then the sim gap
    ("reach 1st30", "first30.reach_rate", "{:.0%}"),
    ("reach last30", "last30.reach_rate", "{:.0%}"),
    ("dist last30", "last30.final_distance", "{:.2f}"),
    ("speed last30", "last30.max_tip_speed", "{:.2f}"),
    ("R W=0", "first_return", "{:.2f}"),
    ("R best", "best_return", "{:.2f}"),
    ("best wins", "best_reach_rate", "{:.0%}"),
    ("best speed", "best.max_tip_speed", "{:.2f}"),
    ("|", None, "|"),
    ("reach last30", "gap_last30.reach_rate", "{:.0%}"),
    ("dist last30", "gap_last30.final_distance", "{:.2f}"),
    ("speed last30", "gap_last30.max_tip_speed", "{:.2f}"),
    ("best wins", "best_on_gap_reach_rate", "{:.0%}"),
    ("best speed", "best_on_gap.max_tip_speed", "{:.2f}"),
)


def print_table(rows: list[dict], gap: str, seeds: int, seconds: float) -> None:
    print(
        f"hill-climbed linear torque policy, mean of {seeds} seed(s); 'last30': the 30 "
        f"candidates tried last, 'best': the kept W; right of | the same policies on the "
        f"'{gap}' sim gap"
    )
    for line in range(2):
        cells = [f"{'mode' if line else '':<10}"]
        for head, key, _ in COLUMNS:
            words = head.split() + [""]
            cells.append(" |" if key is None else f"{words[line]:>7}")
        print("".join(cells))
    for r in rows:
        cells = [f"{r['mode']:<10}"]
        cells += [" |" if key is None else f"{fmt.format(r[key]):>7}" for _, key, fmt in COLUMNS]
        print("".join(cells))
    print(
        f"reach: the hand touches the tube; dist: final distance (m); speed: max tip speed "
        f"(m/s); R: discounted return. {seconds:.1f} s"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pixelreach.lesson", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument(
        "--episodes", type=int, default=120, help="hill-climbing episodes per mode and seed"
    )
    parser.add_argument(
        "--sigma",
        type=float,
        default=0.25,
        help="half-width of the uniform perturbation of each entry of W",
    )
    parser.add_argument("--seed", type=int, default=0, help="first seed")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per mode, averaged")
    parser.add_argument("--max-steps", type=int, default=50, help="episode length (0.1 s steps)")
    parser.add_argument("--gap", default=simgap.DEFAULT, help="sim-gap preset for the real arm")
    parser.add_argument("--modes", default=",".join(MODES), help="comma-separated reward modes")
    parser.add_argument("--out", default="outputs/lesson.json", help="JSON file to write")
    args = parser.parse_args(argv)
    try:
        gap = simgap.resolve(args.gap) or "none"
    except ValueError as err:
        parser.error(str(err))
    modes = args.modes.split(",")
    for m in modes:
        if m not in REWARDS:  # any registered mode runs; the default compares the lesson's
            parser.error(f"unknown mode {m!r}; choose from {', '.join(REWARDS)}")
    if args.episodes < WINDOW or args.seeds < 1:
        parser.error(f"--episodes must be >= {WINDOW} and --seeds >= 1")
    seeds = list(range(args.seed, args.seed + args.seeds))
    t0 = time.perf_counter()
    rows = [run_mode(m, args.episodes, args.sigma, seeds, gap, args.max_steps) for m in modes]
    seconds = time.perf_counter() - t0
    print_table(rows, gap, args.seeds, seconds)
    config = {k: getattr(args, k) for k in ("episodes", "sigma", "seed", "seeds", "max_steps")}
    out = write_json(
        {
            "config": {**config, "gap": gap, "sim_gap": simgap.PRESETS[gap].to_dict()},
            "rows": rows,
            "wall_seconds": round(seconds, 2),
        },
        Path(args.out),
    )
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
