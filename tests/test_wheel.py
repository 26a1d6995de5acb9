"""The installed app, as a user gets it: a wheel, a fresh venv, a directory outside the repo.

Slow (a venv with torch and pybullet, about a minute), so it runs under its own marker:
``make test-wheel`` (CI runs it after the default suite).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TORCH = os.environ.get("TORCH", "torch==2.13.0")

pytestmark = pytest.mark.wheel


def sh(*args, cwd, timeout=900) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=timeout
    )
    assert proc.returncode == 0, f"{args}\n{proc.stdout[-2000:]}\n{proc.stderr[-3000:]}"
    return proc


def test_the_wheel_trains_evaluates_and_summarises_from_anywhere(tmp_path):
    dist = tmp_path / "dist"
    sh(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", dist, ROOT, cwd=tmp_path)
    (wheel,) = dist.glob("pixelreach-*.whl")
    venv = tmp_path / "venv"
    sh(sys.executable, "-m", "venv", venv, cwd=tmp_path)
    pip, bin_ = venv / "bin" / "pip", venv / "bin"
    sh(pip, "install", "-q", TORCH, cwd=tmp_path)
    sh(pip, "install", "-q", wheel, cwd=tmp_path)

    work = tmp_path / "elsewhere"  # no repository files here: only what the wheel installed
    work.mkdir()
    run = work / "run"
    sh(bin_ / "pixelreach-train", "+experiment=debug", f"hydra.run.dir={run}", cwd=work)
    results = json.loads((run / "results.json").read_text())
    assert results["episodes"] == 6 and (run / "checkpoint.pt").is_file()

    out = sh(bin_ / "pixelreach-evaluate", f"checkpoint={run}", "episodes=2", cwd=work)
    assert "reach rate" in out.stdout and (run / "eval_clean.json").is_file()

    sweep = work / "sweep"
    sh(bin_ / "python", "-m", "pixelreach", "train", "-m", "+experiment=debug",
       "train.video_episodes=0", "seed=0,1", f"hydra.sweep.dir={sweep}", cwd=work)  # fmt: skip
    out = sh(bin_ / "pixelreach-study", sweep, cwd=work)
    assert (sweep / "study.md").is_file() and "mean_accuracy" in out.stdout
    site = next((venv / "lib").glob("python*/site-packages"))
    assert (site / "pixelreach" / "conf" / "config.yaml").is_file()


def test_the_wheel_and_sdist_hold_the_user_tools_and_no_page_generator(tmp_path):
    """docsgen/ writes this repository's docs/, which neither distribution carries."""
    import tarfile
    import zipfile

    sh(sys.executable, "-m", "build", "--outdir", tmp_path, ROOT, cwd=tmp_path)
    (wheel,) = tmp_path.glob("pixelreach-*.whl")
    (sdist,) = tmp_path.glob("pixelreach-*.tar.gz")
    in_wheel = zipfile.ZipFile(wheel).namelist()
    with tarfile.open(sdist) as tar:  # pixelreach-<version>/<path>
        in_sdist = [name.partition("/")[2] for name in tar.getnames()]
    for names in (in_wheel, in_sdist):
        assert "pixelreach/tools/table_data.py" in names and "pixelreach/tools/study.py" in names
        assert [n for n in names if n.startswith("docsgen/")] == []
        assert "pixelreach/tools/tables.py" not in names
        assert "pixelreach/py.typed" in names and "pixelreach/conf/hydra/help/train.yaml" in names
