"""Record the golden digests for this machine's kernels: ``make golden``.

The digests are computed by the reference code, not the code checked out: a worktree of the
commit named in sets.json runs trajectories.py (this checkout's file, with that commit's package
and test helpers). A machine whose digests equal a recorded set's adds its kernel fingerprint to
that set; one whose digests are new adds a set. ``--guard`` also rewrites the behaviour guard's
reference trajectories (guard.npz) from the same run: only do that on purpose, since the guard
is what tells a behaviour change from rounding."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from pixelreach.tools.bench_env import cpu_name

from .fingerprint import fingerprint

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SETS = HERE / "sets.json"
GUARD = HERE / "guard.npz"
KINDS = {"env": ("numpy",), "agent": ("torch",)}  # the kernels each kind of digest depends on

RUN_IN_REFERENCE = """
import importlib.util, json, sys
spec = importlib.util.spec_from_file_location("golden_trajectories", sys.argv[1])
traj = importlib.util.module_from_spec(spec)
spec.loader.exec_module(traj)
import pixelreach
assert pixelreach.__file__.startswith(sys.argv[2]), pixelreach.__file__
runs = traj.compute_all()
digests = {
    "env": {name: traj.env_digest(r) for name, r in runs["env"].items()},
    "agent": {name: traj.agent_digest(t) for name, t in runs["agent"].items()},
}
json.dump(digests, open(sys.argv[3], "w"))
traj.save_guard(runs, sys.argv[4])
"""


def machine() -> str:
    """The CPU's name and what picks the BLAS kernels, for the record's readers."""
    coretype = os.environ.get("OPENBLAS_CORETYPE")
    blas = f"OPENBLAS_CORETYPE={coretype}" if coretype else "OPENBLAS_CORETYPE unset"
    return f"{cpu_name()}, {blas}"


def run_reference(commit: str, tmp: Path) -> tuple[dict, Path]:
    tree = tmp / "reference"
    git = ["git", "-C", str(ROOT)]
    subprocess.run([*git, "worktree", "add", "--detach", str(tree), commit], check=True)
    try:
        digests, guard = tmp / "digests.json", tmp / "guard.npz"
        env = {**os.environ, "PYTHONPATH": str(tree)}
        args = [str(HERE / "trajectories.py"), str(tree), str(digests), str(guard)]
        subprocess.run(
            [sys.executable, "-c", RUN_IN_REFERENCE, *args], cwd=tree, env=env, check=True
        )
        return json.loads(digests.read_text()), guard
    finally:
        subprocess.run([*git, "worktree", "remove", "--force", str(tree)], check=True)


def merge(sets: list[dict], digests: dict, key: str, where: str) -> str:
    """Add this fingerprint to the set with these digests, or a new set; say which."""
    for entry in sets:
        if entry["digests"] == digests:
            if key in entry["fingerprints"]:
                return f"fingerprint {key} already computes set {entry['name']!r}"
            entry["fingerprints"][key] = where
            return f"fingerprint {key} computes set {entry['name']!r}: added"
    name = f"set{len(sets) + 1}"
    sets.append(
        {"name": name, "recorded_on": where, "fingerprints": {key: where}, "digests": digests}
    )
    return f"fingerprint {key} computes new digests: set {name!r} added"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="make golden", description=__doc__.splitlines()[0])
    parser.add_argument("--guard", action="store_true", help="also rewrite guard.npz")
    args = parser.parse_args(argv)
    data = json.loads(SETS.read_text())
    where = machine()
    with tempfile.TemporaryDirectory() as tmp:
        digests, guard = run_reference(data["reference"], Path(tmp))
        for kind, kinds in KINDS.items():
            print(merge(data[kind], digests[kind], fingerprint(kinds), where), f"({kind})")
        if args.guard:
            shutil.copyfile(guard, GUARD)
            print(f"wrote {GUARD.relative_to(ROOT)}")
    SETS.write_text(json.dumps(data, indent=2) + "\n")
    print(f"wrote {SETS.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
