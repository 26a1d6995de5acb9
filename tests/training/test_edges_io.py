"""A full disk and a read-only run directory (a small tmpfs, mounted for the test: root only),
Gymnasium's time limit, and the videos' codec."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import pixelreach  # noqa: F401  (registers PixelReach-v0)
from pixelreach.camera import write_mp4
from pixelreach.training import checkpoint

ROOT = Path(__file__).resolve().parents[2]
TINY = ["+experiment=debug", "train.episodes=2", "env.max_steps=10", "train.video_episodes=0"]


@contextlib.contextmanager
def tmpfs(path: Path, size: str):
    path.mkdir()
    if (
        os.geteuid() != 0
        or subprocess.run(
            ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True
        ).returncode
    ):
        pytest.skip("needs root to mount a tmpfs")
    try:
        yield path
    finally:
        subprocess.run(["umount", "-l", str(path)], check=False)


def fill(directory: Path) -> None:
    """Write zeros until the filesystem is full."""
    with open(directory / "filler", "wb") as f, contextlib.suppress(OSError):
        while True:
            f.write(b"\0" * 65536)
            f.flush()


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_a_full_disk_at_a_checkpoint_is_one_line_and_keeps_the_last_good_one(tmp_path):
    with tmpfs(tmp_path / "disk", "64m") as disk:
        run = disk / "run"
        args = ["+experiment=debug", "train.episodes=500", "train.checkpoint_every=1"]
        proc = subprocess.Popen(
            [sys.executable, "train.py", *args, f"hydra.run.dir={run}"],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.time() + 120
        while not (run / checkpoint.FILENAME).exists():
            assert proc.poll() is None and time.time() < deadline, proc.communicate()
            time.sleep(0.02)
        fill(disk)
        try:
            _, err = proc.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGINT)
            raise
        assert proc.returncode == 1, err
        lines = [line for line in err.splitlines() if line.strip()]
        assert len(lines) == 1 and lines[0].startswith("error: cannot write"), err
        assert not list(run.glob(".*.part*"))  # no half-written temporary
        assert checkpoint.load(run)["progress"]["episode"] >= 1  # the last good one


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_evaluate_checks_a_read_only_run_dir_before_playing(tmp_path):
    with tmpfs(tmp_path / "disk", "64m") as disk:
        run = disk / "run"
        train = [sys.executable, "train.py", *TINY, f"hydra.run.dir={run}"]
        assert subprocess.run(train, cwd=ROOT, capture_output=True).returncode == 0
        subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "evaluate.py", f"checkpoint={run}", "episodes=100000"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == 2
        assert (
            proc.stderr.strip().startswith("error: checkpoint=") and "cannot write" in proc.stderr
        )
        assert len(proc.stderr.strip().splitlines()) == 1
        assert time.perf_counter() - t0 < 60  # refused before 100000 episodes


def under_file_size_limit(limit: int, *args: str) -> subprocess.CompletedProcess:
    """train.py under ``ulimit -f`` of ``limit`` bytes: a longer write fails with EFBIG (the
    limit's SIGXFSZ ignored, as Python and most shells' children have it)."""
    import resource

    def limited():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(
            resource.RLIMIT_FSIZE, (limit, resource.getrlimit(resource.RLIMIT_FSIZE)[1])
        )

    return subprocess.run(
        [sys.executable, "train.py", *args], cwd=ROOT, capture_output=True, text=True,
        timeout=300, preexec_fn=limited,
    )  # fmt: skip


# A first checkpoint of these runs takes ~0.5 MB, each episode after it ~0.13 MB more (replay).
FIRST_CHECKPOINT_FAILS, SECOND_FAILS = 200_000, 580_000


def test_a_write_error_before_the_first_checkpoint_leaves_no_run_dir(tmp_path):
    run = tmp_path / "run"
    proc = under_file_size_limit(FIRST_CHECKPOINT_FAILS, *TINY, f"hydra.run.dir={run}")
    assert proc.returncode == 1, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "file size limit (ulimit -f)" in lines[0], proc.stderr
    assert not run.exists()  # as a run stopped before its first checkpoint: free to use again


@pytest.mark.slow  # the full disk above keeps the last checkpoint in the default suite
def test_a_write_error_after_the_first_checkpoint_keeps_the_run_resumable(tmp_path):
    from pixelreach.cli import resume
    from pixelreach.training.config import register

    run = tmp_path / "run"
    args = [*TINY, "train.episodes=3", "train.checkpoint_every=1", f"hydra.run.dir={run}"]
    proc = under_file_size_limit(SECOND_FAILS, *args)
    assert proc.returncode == 1, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].endswith(f"resume with train.resume={run}"), proc.stderr
    assert checkpoint.load(run)["progress"]["episode"] == 1  # the last good one, whole
    assert not list(run.glob(".*.part*"))
    register()
    resume.check(run)  # a resume of it is accepted


# -------------------------------------------------- 13. Gymnasium's time limit


def _play(env, limit: int = 500):
    env.reset(seed=0)
    for t in range(1, limit + 1):
        _, reward, terminated, truncated, info = env.step(t % 2)  # back and forth, no contact
        if terminated or truncated:
            return t, info["outcome"], reward, truncated
    raise AssertionError("no end")


@pytest.mark.parametrize(
    "kwargs, steps",
    [({}, 100), ({"max_episode_steps": 6}, 6), ({"max_steps": 7}, 7), ({"max_steps": 130}, 130)],
)
def test_the_time_limit_is_the_reports_timeout(kwargs, steps):
    env = gym.make("PixelReach-v0", **kwargs)
    try:
        assert env.spec.max_episode_steps == steps == env.unwrapped.max_steps
        assert _play(env) == (steps, "timeout", -2 * env.unwrapped.cfg.reward_k, True)
    finally:
        env.close()


# -------------------------------------------------- 14. videos a browser plays


def test_videos_are_h264_yuv420p_with_even_sizes(tmp_path):
    av = pytest.importorskip("av")
    frames = [np.full((63, 65, 3), k * 20, np.uint8) for k in range(5)]
    path = write_mp4(frames, tmp_path / "v.mp4", scale=1)
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264"
        assert stream.codec_context.pix_fmt == "yuv420p"
        assert (stream.width, stream.height) == (66, 64)
        assert sum(1 for _ in container.decode(stream)) == 5


def test_without_pyav_opencv_writes_the_video(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "av", None)  # as if PyAV were not installed
    path = write_mp4([np.zeros((64, 64, 3), np.uint8)] * 3, tmp_path / "v.mp4", scale=2)
    assert path.stat().st_size > 0


def test_gymnasiums_record_video_works_with_moviepy(tmp_path):
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    env = RecordVideo(
        gym.make("PixelReach-v0", render_mode="rgb_array", max_episode_steps=5),
        str(tmp_path),
        disable_logger=True,
    )
    try:
        _play(env)
    finally:
        env.close()
    assert [p.suffix for p in tmp_path.iterdir()] == [".mp4"]
