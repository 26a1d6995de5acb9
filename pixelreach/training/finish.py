"""A trained run's end: episodes.csv, a few greedy episodes as videos and frame strips, then
results.json, each written once however often a resume finishes the run again."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from pixelreach.camera import frame_strip, write_mp4
from pixelreach.env import PixelReachEnv
from pixelreach.training.config import Config, env_kwargs
from pixelreach.training.episodes import play_greedy
from pixelreach.training.files import atomic_path, write_csv, write_json
from pixelreach.training.progress import Progress
from pixelreach.training.runlog import RunLog
from pixelreach.training.stop import Interrupted, StopFlag

# results.json's figures that time the machine, not the run: two runs of one seed differ there
TIMINGS = ("wall_seconds", "steps_per_second", "eval_wall_seconds")


def finish(cfg: Config, run_dir: Path, prog: Progress, agent, log: RunLog, stop: StopFlag) -> dict:
    """episodes.csv, a few greedy episodes as video and frame strips, then results.json: a run
    with results.json is complete, and finishing it again (a resume) records nothing twice."""
    results = {
        "episodes": prog.episode,
        "steps": prog.steps,
        "wall_seconds": round(prog.wall_seconds, 3),
        "stopped_by": "episodes" if prog.episode >= cfg.train.episodes else "max_minutes",
        "steps_per_second": round(prog.steps / max(prog.wall_seconds, 1e-9), 1),
        **prog.tally.summary(),
        **prog.evals.summary(),
        "outcomes": dict(prog.tally.counts()),
        **{
            f"{k}_last100": float(np.mean([h[k] for h in prog.history[-100:]]))
            for k in ("final_distance", "max_tip_speed")
        },
        "config": asdict(cfg),
    }
    if prog.history:
        write_csv(prog.history, run_dir / "episodes.csv")
    results["greedy_videos"] = recorded_greedy(run_dir, prog.episode, cfg.train.video_episodes)
    if results["greedy_videos"] is None:
        results["greedy_videos"] = record_greedy(cfg, agent, log, run_dir, prog.episode, stop)
    write_json(results, run_dir / "results.json")
    return results


def recorded_greedy(run_dir: Path, episode: int, wanted: int) -> list[str] | None:
    """The videos an earlier finish of this very run already recorded, None if it did not."""
    path = run_dir / "results.json"
    if not path.is_file():
        return None
    done = json.loads(path.read_text())
    videos = done.get("greedy_videos")
    if done.get("episodes") != episode or videos is None or len(videos) != wanted:
        return None
    return videos if all((run_dir / v).is_file() for v in videos) else None


def record_greedy(
    cfg: Config, agent, log: RunLog, run_dir: Path, step: int, stop: StopFlag
) -> list[str]:
    """mp4s first, then every frame strip at once: an interrupt in between leaves whole files
    only and no image in TensorBoard, so the resume that records them again adds each once."""
    names, strips = [], []
    env = PixelReachEnv(**env_kwargs(cfg), render_mode="rgb_array")
    pixels = cfg.env.obs == "pixels"  # a state observation is no picture: strip the views
    try:
        for k in range(cfg.train.video_episodes):
            played = play_greedy(env, agent, seed=cfg.seed + 1000 + k, frames=pixels, views=True)
            name = f"greedy_{k}_{played.outcome}.mp4"
            with atomic_path(run_dir / name) as tmp:
                write_mp4(played.views, tmp, scale=1)
            names.append(name)
            strips.append(frame_strip(played.frames if pixels else played.views))
            if stop.raised:
                raise Interrupted(
                    f"interrupted while recording the greedy videos; the run is trained: "
                    f"train.resume={run_dir} records them"
                )
    finally:
        env.close()
    for k, strip in enumerate(strips):
        log.frames(f"greedy/episode_{k}", strip, step)  # the outcome is in the mp4's name
    log.writer.flush()
    return names
