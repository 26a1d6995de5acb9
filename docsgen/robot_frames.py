"""Each robot as its side camera sees it, and the iiwa's meshes beside the shapes it is drawn
with, with what a frame of each costs.

    python -m docsgen.robot_frames docs/robot_frames.png --docs
    python -m docsgen.robot_frames docs/iiwa_two_cameras.png --two-cameras

Each panel is the 64 x 64 frame the agent gets (upscaled 3x, nearest), the robot at its rest
pose and the tube at the robot's default place. The last panel renders pybullet_data's
kuka_iiwa/model.urdf, meshes and all, in the iiwa's place and pose. With ``--docs`` the bare
render times (TinyRenderer, 64 x 64, median of 5 blocks of 200 frames, interleaved) go to
docs/data/robot-frames.json. With ``--two-cameras`` the figure is +experiment=iiwa_reach_sac_2cam's
two frames instead, of one bent pose and the same pose turned about the base: the side view
barely tells them apart, the top view does.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np
import pybullet_data

from pixelreach.camera import upscale, write_png
from pixelreach.env import PixelReachEnv
from pixelreach.sim import ROBOTS
from pixelreach.sim.client import pybullet
from pixelreach.sim.robots import iiwa_urdf
from pixelreach.tools.bench_env import cpu_name
from pixelreach.tools.table_data import dumps, rows_table
from pixelreach.training.files import atomic_path

SHOWN = ("udacity", "udacity4", "iiwa")


def meshes_in_place(env: PixelReachEnv) -> None:
    """Swap the env's iiwa for pybullet_data's meshed model at the same joint angles."""
    sim, arm = env.sim, env.arm
    model = str(Path(pybullet_data.getDataPath()) / iiwa_urdf.SOURCE)
    body = sim.load_urdf(model)
    for j, name in enumerate(iiwa_urdf.JOINTS):
        sim.teleport_joint(body, j, float(arm.angles[arm.joint_names.index(name)]))
    sim.call(pybullet.removeBody, arm.body)


# The iiwa bent towards a goal in the x-z plane (rad, joints A1-A7), and the same bent pose with
# its base joint A1 turned out of that plane.
BENT = (0.0, 0.7, 0.0, -1.0, 0.0, 0.6, 0.0)
TURNED = (0.6, *BENT[1:])


def two_camera_frames(path: Path) -> None:
    """The side and the top frame of iiwa_reach_sac_2cam at BENT and at TURNED, side by side."""
    from pixelreach.cli.checks import config_of
    from pixelreach.training.config import env_kwargs

    env = PixelReachEnv(**env_kwargs(config_of(["+experiment=iiwa_reach_sac_2cam"])))
    env.reset(seed=0)
    panels = []
    for pose in (BENT, TURNED):
        env.arm.set_angles(pose)
        panels += [upscale(env.camera.frame(), 3), upscale(env.camera2.frame(), 3)]
    env.close()
    gap = np.full((192, 6, 3), 255, np.uint8)
    row = [p for panel in panels for p in (panel, gap)][:-1]
    with atomic_path(path) as tmp:
        write_png(np.concatenate(row, axis=1), tmp)
    print(f"wrote {path}")


def render_ms(env: PixelReachEnv, blocks: int = 5, n: int = 200) -> list[float]:
    cam, spec = env.camera, env.camera.spec
    times = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(n):
            env.sim.render(spec.width, spec.height, cam.view, cam.proj)
        times.append((time.perf_counter() - t0) / n * 1e3)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--docs", action="store_true", help="write docs/data/robot-frames.json")
    parser.add_argument(
        "--two-cameras", action="store_true", help="iiwa_reach_sac_2cam's side and top frames"
    )
    args = parser.parse_args()
    if args.two_cameras:
        two_camera_frames(args.out)
        return
    envs = {name: PixelReachEnv(robot=name, dof=max(ROBOTS[name].controlled)) for name in SHOWN}
    envs["iiwa meshes"] = PixelReachEnv(robot="iiwa", dof=7)
    frames = {}
    for name, env in envs.items():
        env.reset(seed=0)
        if name == "iiwa meshes":
            meshes_in_place(env)
        frames[name] = env.camera.frame()
    times: dict[str, list[float]] = {name: [] for name in envs}
    for _ in range(5):  # interleaved: a busy machine slows them alike
        for name, env in envs.items():
            times[name] += render_ms(env, blocks=1)
    for env in envs.values():
        env.close()
    gap = np.full((192, 6, 3), 255, np.uint8)
    panels = [p for f in frames.values() for p in (upscale(f, 3), gap)][:-1]
    with atomic_path(args.out) as tmp:
        write_png(np.concatenate(panels, axis=1), tmp)
    print(f"wrote {args.out}")
    base = statistics.median(times["udacity"])
    rows = [
        [name, f"{statistics.median(t):.3f}", f"{statistics.median(t) / base:.2f}"]
        for name, t in times.items()
    ]
    for row in rows:
        print("  ".join(row))
    if args.docs:
        table = rows_table(
            ["robot (panel, left to right)", "64 x 64 frame (ms)", "over the Udacity arm's"],
            rows,
            source=f"python -m docsgen.robot_frames {args.out} --docs",
            machine=f"{cpu_name()}, 2 cores",
            note="bare TinyRenderer calls of the env's own camera, ground and tube included; "
            "median of 5 interleaved blocks of 200 frames; the machine's load average was "
            f"{os.getloadavg()[0]:.1f} on its 2 cores as they ended",
        )
        path = Path(__file__).resolve().parents[1] / "docs" / "data" / "robot-frames.json"
        path.write_text(dumps(table))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
