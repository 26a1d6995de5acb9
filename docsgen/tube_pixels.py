"""How many pixels the 2-D field's tube covers in each camera tried, and a frame of each; with
``--goal``, the same for the point task's goal sphere (what SAC from pixels must see).

    python -m docsgen.tube_pixels docs/task2d_tube_frames.png --docs
    python -m docsgen.tube_pixels docs/point_goal_frames.png --goal --docs

For each camera and each of the task's evaluation placements (the arm at rest), the tube's
pixels are those that change when the tube is taken out of the scene. Its width is the widest
row of them (pixels across the image), its area their count; an arm in front hides some. The
table goes to docs/data/task2d-tube-pixels.json with ``--docs``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from pixelreach.camera import upscale, write_png
from pixelreach.env import PixelReachEnv
from pixelreach.tools.table_data import rows_table
from pixelreach.training.files import atomic_path

FIELD = {  # the 2-D field as +experiment=task_2d sets it
    "dof": 3,
    "objective": "gripper",
    "target_placement": "annulus",
    "target_radius_range": [0.9, 1.3],
    "target_angle_range": [-1.0, 1.0],
    "base_limit": 1.2,
}
# The top view over the annulus alone (x 0.4-1.35 m, y +-1.15 m at the tube's top, 0.15 m):
# centred on it, from the same height, with a narrower field of view.
TOP_CLOSE = {"eye": [0.85, 0.0, 3.6], "target": [0.85, 0.0, 0.0], "fov": 38.0}
# cameras=side_wrist's second camera: level, 0.7 m above the gripper, looking straight down
WRIST = {
    "mount": "gripper",
    "eye": [0.0, 0.0, 0.7],
    "target": [0.0, 0.0, -1.0],
    "up": [1.0, 0.0, 0.0],
    "fov": 60.0,
}
CAMERAS = {  # name -> (which camera's frame, the env's camera keywords)
    "side, 64 x 64 (the report's)": ("camera", {}),
    "top, 64 x 64 (task_2d's second)": ("camera2", {"camera2": {}}),
    "top close, 64 x 64": ("camera2", {"camera2": TOP_CLOSE}),
    "wrist, 64 x 64": ("camera2", {"camera2": WRIST}),
    "side, 128 x 128": ("camera", {"camera": {"width": 128, "height": 128}}),
    "top, 128 x 128": (
        "camera2",
        {"camera": {"width": 128, "height": 128}, "camera2": {"width": 128, "height": 128}},
    ),
}
AWAY = 100.0  # metres along x: a tube placed here is out of every view
POINT = {"task": "point", "control": "torque", "reward": "shaped"}
# +experiment=reach_sac_pixels's camera: 1.75 m from the arm's plane, framing its reach
REACH_VIEW = {"eye": [0.7, -1.75, 0.95], "target": [0.7, 0.0, 0.95]}
GOAL_CAMERAS = {  # name -> the point task env's keywords
    "side, sphere 0.05 m (the report's camera, the tolerance's radius)": {},
    "reach view, sphere 0.05 m": {"camera": REACH_VIEW},
    "reach view, sphere 0.08 m (reach_sac_pixels)": {
        "camera": REACH_VIEW,
        "goal_marker_radius": 0.08,
    },
}


def tube_mask(env: PixelReachEnv, which: str) -> tuple[np.ndarray, np.ndarray]:
    """The frame of ``which`` camera, and where it changes without the tube."""
    camera = getattr(env, which)
    world = env.world
    frame = camera.frame()
    x, y = world.tube_x, world.tube_y
    world.place_tube(AWAY)
    empty = camera.frame()
    world.place_tube(x, y)
    return frame, np.any(frame != empty, axis=2)


def goal_mask(env: PixelReachEnv) -> tuple[np.ndarray, np.ndarray]:
    """The frame, and where it changes when only the goal moves out of view."""
    frame = env.camera.frame()
    goal = env.task.goal.copy()
    env.world.sim.move_body(env.task.marker, goal + np.array([AWAY, 0.0, 0.0]))
    empty = env.camera.frame()
    env.world.sim.move_body(env.task.marker, goal)
    return frame, np.any(frame != empty, axis=2)


def measure_goal(placements: int = 25, seed: int = 2026) -> tuple[list[dict], list[np.ndarray]]:
    """Per camera and sphere: the goal's width and area over the point task's placements."""
    rows, frames = [], []
    for name, kwargs in GOAL_CAMERAS.items():
        env = PixelReachEnv(**POINT, **kwargs)
        try:
            widths, areas = [], []
            for i, placement in enumerate(env.evaluation_placements(placements, seed)):
                env.reset(seed=i, options=placement)
                mask = goal_mask(env)[1]
                widths.append(int(mask.sum(axis=1).max()))
                areas.append(int(mask.sum()))
            env.reset(seed=0, options={"goal_radius": 1.2, "goal_angle": 1.0})
            frames.append(goal_mask(env)[0])
        finally:
            env.close()
        rows.append({"camera": name, "widths": widths, "areas": areas})
    return rows, frames


def measure(placements: int = 25, seed: int = 2026) -> tuple[list[dict], list[np.ndarray]]:
    """Per camera: the tube's width and area over the placements, and one frame."""
    rows, frames = [], []
    for name, (which, kwargs) in CAMERAS.items():
        env = PixelReachEnv(**FIELD, **kwargs)
        try:
            widths, areas = [], []
            options = env.evaluation_placements(placements, seed)
            for i, placement in enumerate(options):
                env.reset(seed=i, options=placement)
                frame, mask = tube_mask(env, which)
                widths.append(int(mask.sum(axis=1).max()))
                areas.append(int(mask.sum()))
            env.reset(seed=0, options={"target_radius": 1.1, "target_angle": 0.5})
            frames.append(tube_mask(env, which)[0])
        finally:
            env.close()
        rows.append({"camera": name, "widths": widths, "areas": areas})
    return rows, frames


def table(rows: list[dict], goal: bool = False) -> dict:
    from pixelreach.tools.bench_env import now

    what, task = ("goal", "the point task") if goal else ("tube", "+experiment=task_2d")
    figure_path = "docs/point_goal_frames.png" if goal else "docs/task2d_tube_frames.png"
    flag = " --goal" if goal else ""

    def spread(values: list[int]) -> list[float]:
        return [float(np.median(values)), min(values), max(values)]

    return rows_table(
        [
            "camera",
            {"title": f"{what} width, pixels: median (min-max)", "format": "{:.0f} ({}–{})"},
            {"title": f"{what} area, pixels", "format": "{:.0f} ({}–{})"},
            {"title": "placements where it is hidden", "format": "{}"},
        ],
        [[r["camera"], spread(r["widths"]), spread(r["areas"]), r["areas"].count(0)] for r in rows],
        source=f"python -m docsgen.tube_pixels {figure_path}{flag} --docs",
        note=f"the 25 held-out placements of {task}, the arm at rest",
        when=now(),
    )


def figure(frames: list[np.ndarray], path: Path) -> Path:
    """The frames side by side at one size (64 x 64 ones enlarged twice as much)."""
    side = max(f.shape[0] for f in frames) * 2
    tiles = [upscale(f, side // f.shape[0]) for f in frames]
    gap = np.full((side, 6, 3), 255, np.uint8)
    row = [t for tile in tiles for t in (tile, gap)][:-1]
    with atomic_path(path) as tmp:
        write_png(np.concatenate(row, axis=1), tmp)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("figure", type=Path, help="where to write the frames (png)")
    parser.add_argument("--goal", action="store_true", help="the point task's goal, not the tube")
    parser.add_argument("--docs", action="store_true", help="write docs/data/<table>.json too")
    args = parser.parse_args(argv)
    rows, frames = (measure_goal if args.goal else measure)()
    figure(frames, args.figure)
    data = table(rows, args.goal)
    for row in data["rows"]:
        print(" | ".join(str(c) for c in row))
    if args.docs:
        from docsgen import tables

        tables.save("point-goal-pixels" if args.goal else "task2d-tube-pixels", data)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
