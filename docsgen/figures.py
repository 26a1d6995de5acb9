"""The README's pictures, made by the code they describe.

python -m docsgen.figures frame docs/frame.png      # what the agent sees, and a big view
python -m docsgen.figures curves outputs/bench/learn.json docs/learning.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pixelreach.camera import upscale, write_png
from pixelreach.env import PixelReachEnv
from pixelreach.training.files import atomic_path


def frame_figure(path: Path, angles=(0.9, 0.6)) -> Path:
    """The 64x64 observation (upscaled 4x, nearest) beside the same camera at 256x256."""
    env = PixelReachEnv(render_mode="rgb_array")
    try:
        obs, _ = env.reset(seed=0, options={"angles": np.array(angles)})
        big = env.render()
    finally:
        env.close()
    gap = np.full((256, 8, 3), 255, np.uint8)
    with atomic_path(path) as tmp:
        write_png(np.concatenate([upscale(obs, 4), gap, big], axis=1), tmp)
    return Path(path)


def curves_figure(bench_json: Path, path: Path) -> Path:
    """Last-100 accuracy per episode, one line per seed, one panel per objective."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pixelreach.training.metrics import rolling_accuracy

    data = json.loads(Path(bench_json).read_text())
    objectives = sorted({r["objective"] for r in data["runs"]})
    fig, axes = plt.subplots(1, len(objectives), figsize=(5 * len(objectives), 3.4), squeeze=False)
    for ax, objective in zip(axes[0], objectives, strict=True):
        for run in (r for r in data["runs"] if r["objective"] == objective):
            wins = [o == "win" for o in run["outcomes_per_episode"]]
            ax.plot(
                np.arange(1, len(wins) + 1),
                rolling_accuracy(wins, 100),
                label=f"seed {run['seed']}",
                lw=1.2,
            )
        ax.axhline({"arm": 0.9, "gripper": 0.8}[objective], color="k", ls=":", lw=1, label="rubric")
        ax.set(
            title=f"objective={objective}",
            xlabel="episode",
            ylabel="accuracy (last 100)",
            ylim=(0, 1.02),
        )
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m docsgen.figures")
    sub = parser.add_subparsers(dest="what", required=True)
    f = sub.add_parser("frame", help="a camera frame as the agent sees it")
    f.add_argument("out", type=Path)
    c = sub.add_parser("curves", help="accuracy curves from a bench-learn JSON")
    c.add_argument("bench_json", type=Path)
    c.add_argument("out", type=Path)
    args = parser.parse_args(argv)
    out = (
        frame_figure(args.out) if args.what == "frame" else curves_figure(args.bench_json, args.out)
    )
    print(out)


if __name__ == "__main__":
    main()
