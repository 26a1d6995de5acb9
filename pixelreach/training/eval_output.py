"""What evaluate.py leaves behind: the mp4s and TensorBoard images of the recorded episodes,
and the lines it prints."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pixelreach.camera import side_by_side, write_mp4
from pixelreach.training.files import atomic_path


def write_videos(frames, run_dir: Path, tag: str, results: dict, step: int) -> list[str]:
    """mp4s of what the agent saw (sim-gap noise included) and the same frames as TensorBoard
    image grids, with the headline figures as scalars, in <run dir>/eval."""
    from torch.utils.tensorboard import SummaryWriter

    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    paths = []
    writer = SummaryWriter(str(out))
    try:
        for k, (seen, outcome) in enumerate(frames):
            path = out / f"{tag}_{k}_{outcome}.mp4"
            with atomic_path(path) as tmp:
                write_mp4(seen, tmp, scale=max(1, 256 // seen[0].shape[0]))
            paths.append(str(path))
            pictures = np.stack([side_by_side(f) for f in seen])
            writer.add_images(f"eval_{tag}/episode_{k}", pictures, step, dataformats="NHWC")
        for key in ("reach_rate", "mean_final_distance", "max_tip_speed", "mean_episode_length"):
            writer.add_scalar(f"eval_{tag}/{key}", results[key], step)
    finally:
        writer.close()
    return paths


def print_results(r: dict) -> None:
    counts = ", ".join(f"{k} {v}" for k, v in r["outcomes"].items())
    print(
        f"{r['episodes']} {_policy(r['epsilon'])} episodes of {r['checkpoint']} on the "
        f"{'clean arm' if r['sim_gap'] == 'none' else repr(r['sim_gap']) + ' sim gap'}"
    )
    print(f"  reach rate {r['reach_rate']:.1%}  ({counts})")
    print(
        f"  final distance {r['mean_final_distance']:.3f} m (mean), max tip speed "
        f"{r['max_tip_speed']:.2f} m/s (mean of episodes {r['mean_max_tip_speed']:.2f}), "
        f"episode length {r['mean_episode_length']:.1f} steps"
    )
    for path in r.get("videos", []):
        print(f"  video {path}")
    print(f"  wrote {r['json']}")


def _policy(epsilon: float) -> str:
    return f"epsilon-greedy ({epsilon:g})" if epsilon else "greedy"
