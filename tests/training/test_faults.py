"""Faults of the second pass, one test per class member: refused by the preflight in one line
(before Hydra writes anything), with the directory named left as it was.

In process through ``checks.prepare`` (what train.py runs on its command line), where the
refusal's text is the line printed; the CLI tests at the end check that plumbing once each for
the filesystem and Hydra classes.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pixelreach.cli import app, checks
from pixelreach.training.config import register

from .conftest import ROOT, TINY, one_line_error, run_cli, tree
from .test_edges_io import tmpfs


@pytest.fixture(autouse=True)
def _registered():
    register()


def refused(*argv: str) -> str:
    with pytest.raises(checks.Refused) as err:
        checks.prepare(list(argv))
    line = str(err.value)
    assert "\n" not in line
    return line


@pytest.fixture(scope="module")
def run6(tmp_path_factory) -> Path:
    """A finished run of 6 episodes."""
    run = tmp_path_factory.mktemp("run6") / "run"
    proc = run_cli("train.py", *TINY, "train.episodes=6", f"hydra.run.dir={run}")
    assert proc.returncode == 0, proc.stderr
    return run


# ------------------------------------------------ E. what a resume will and will not do


@pytest.mark.parametrize(
    "override, named",
    [
        ("lr=0.5", "lr=0.5 is not honoured by a resume: the run goes on with its own lr=0.01"),
        ("agent.gamma=0.5", "agent.gamma=0.5 is not honoured by a resume"),
        ("objective=gripper", "env.objective='gripper' is not honoured by a resume"),
    ],
)
def test_a_resume_refuses_a_key_it_would_not_honour(run6, override, named):
    before = tree(run6)
    assert refused(f"train.resume={run6}", override).startswith(f"bad config: {named}")
    assert tree(run6) == before


def test_a_resume_takes_its_own_values_and_train_keys(run6):
    checks.prepare([f"train.resume={run6}", "lr=0.01", "train.episodes=7"])


def test_a_resume_cannot_un_train(run6):
    line = refused(f"train.resume={run6}", "train.episodes=2")
    assert line.startswith("bad config: train.episodes=2 is below the 6 episodes the run has")


def test_a_checkpoint_whose_counters_disagree_is_refused(run6, tmp_path):
    import shutil

    from pixelreach.training import checkpoint

    run = tmp_path / "run"
    shutil.copytree(run6, run)
    bundle = checkpoint.load(run)
    bundle["progress"]["history"] = bundle["progress"]["history"][:3]  # 6 episodes, 3 rows
    checkpoint.save({k: v for k, v in bundle.items() if k != "format"}, run / "checkpoint.pt")
    before = tree(run)
    assert "its counters disagree" in refused(f"train.resume={run}")
    assert tree(run) == before


# ------------------------------------------------ F. consistency, and the key the user typed


@pytest.mark.parametrize(
    "override, start",
    [
        ("agent.eps_end=1.0", "bad config: agent.eps_end=1.0 must be <= agent.eps_start=0.9"),
        ("agent.gamma=2", "bad config: agent.gamma=2.0 must be in [0.0, 1.0]"),
        ("agent.learning_starts=20000", "bad config: agent.learning_starts=20000 must not exceed"),
        ("agent.n_step=101", "bad config: agent.n_step=101 must be <= env.max_steps=100"),
        ("agent.augment_shift=64", "bad config: agent.augment_shift=64 must be below the frame"),
        ("lr=1e300", "bad config: agent.lr=1e+300 must be <= 3.4e38, the largest float32"),
    ],
)
def test_inconsistent_or_unbounded_values_name_the_key_typed(tmp_path, override, start):
    assert refused(override, f"hydra.run.dir={tmp_path / 'run'}").startswith(start)
    assert not (tmp_path / "run").exists()


# ------------------------------------------------ G. Hydra's own errors


@pytest.mark.parametrize(
    "argv, start",
    [
        (["env.max_steps"], "bad override 'env.max_steps': "),
        (["cameras=nope"], "bad config: In 'config': Could not find 'cameras/nope'"),
        (["-m", "lr=0.1,abc"], "bad config: Error merging override lr=abc"),
        (["-m", "cameras=side,nope"], "bad config: In 'config': Could not find 'cameras/nope'"),
        (["env.camera2.fov=50"], "bad config: env.camera2.fov=50 is a key of env.camera2, which"),
    ],
)
def test_hydras_errors_are_one_line_naming_the_key(tmp_path, argv, start):
    line = refused(*argv, f"hydra.run.dir={tmp_path / 'run'}", f"hydra.sweep.dir={tmp_path}/s")
    assert line.startswith(start), line
    assert not (tmp_path / "run").exists() and not (tmp_path / "s").exists()


def test_a_sweep_jobs_folder_as_a_value_says_how_to_quote_it(tmp_path):
    """evaluate.py checkpoint=<a job of a sweep>: its name holds = , and +."""
    from pixelreach.training import evaluate

    job = tmp_path / "0_+experiment=task_2d,seed=0"
    evaluate.register()
    with pytest.raises(checks.Refused) as err:
        app.check_evaluate([f"checkpoint={job}"])
    assert str(err.value).endswith(
        f"quote a value holding = , + spaces or brackets: checkpoint='{job}'"
    )
    app.check_evaluate([f"checkpoint='{job}'"])  # quoted, it composes


def test_hydras_full_error_is_still_the_way_to_its_trace(tmp_path, monkeypatch):
    monkeypatch.setenv("HYDRA_FULL_ERROR", "1")
    assert checks.prepare(["env.max_steps"]) == ["env.max_steps"]  # left to Hydra


# ------------------------------------------------ D. the filesystem, B4. a start that was killed


def test_a_run_dir_name_too_long_is_one_line_and_nothing_is_made(tmp_path):
    run = tmp_path / "new" / ("x" * 300)
    line = refused(*TINY, f"hydra.run.dir={run}")
    assert line.startswith(f"hydra.run.dir={run}: ") and line.endswith("File name too long")
    assert not (tmp_path / "new").exists()


def test_a_sweep_whose_job_folders_would_be_too_long_is_refused(tmp_path):
    line = refused("-m", *TINY, f"train.eval_seed={'1' * 300},2", f"hydra.sweep.dir={tmp_path}/s")
    assert "would be a folder named" in line and "over the filesystem's 255" in line
    assert not (tmp_path / "s").exists()


def test_a_dir_holding_only_the_lock_of_a_killed_start_is_free_again(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "run.lock").touch()
    checks.prepare([*TINY, f"hydra.run.dir={run}"])


def test_a_read_only_run_dir_is_one_line_through_the_cli(tmp_path):
    with tmpfs(tmp_path / "disk", "4m") as disk:
        (disk / "empty").mkdir()
        subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
        for run in (disk / "new", disk / "empty"):
            proc = run_cli("train.py", *TINY, f"hydra.run.dir={run}")
            assert proc.returncode == 2
            line = one_line_error(proc)
            assert line.startswith(f"error: hydra.run.dir={run}: cannot create the run's files")
            assert line.endswith("Read-only file system")


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root to run as another user")
def test_a_run_dir_without_write_permission_is_one_line(tmp_path):
    """As the user nobody, in a folder only root may write."""
    tmp_path.chmod(0o755)
    proc = subprocess.run(
        ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", sys.executable,
         str(ROOT / "train.py"), *TINY, f"hydra.run.dir={tmp_path / 'run'}"],
        cwd="/", capture_output=True, text=True, timeout=300,
        env={**os.environ, "HOME": "/tmp"},
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert one_line_error(proc).endswith("Permission denied")
    assert not (tmp_path / "run").exists()


# ------------------------------------------------ H. leftovers of a kill


def test_a_resume_removes_the_temporaries_a_kill_left(run6, tmp_path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(run6, run)
    orphan = run / ".greedy_0_win.1a2b3c4d.part.mp4"
    orphan.write_bytes(b"half a video")
    proc = run_cli("train.py", f"train.resume={run}", "train.episodes=7")
    assert proc.returncode == 0, proc.stderr
    assert not orphan.exists() and not list(run.glob(".*.part*"))


def test_a_write_stopped_by_the_file_size_limit_says_so(tmp_path):
    import resource

    from pixelreach.training.checkpoint import write_failure

    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2**40, hard))  # finite, and far above any file
    try:
        code, why = write_failure(tmp_path / "checkpoint.pt")
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    assert why == f"file too large for the file size limit (ulimit -f) of {2**40} bytes"
    if soft == resource.RLIM_INFINITY:  # no limit: the cause stays unknown
        assert write_failure(tmp_path / "checkpoint.pt")[1] == "Input/output error"


@pytest.mark.slow  # 18 s; a kill and its resume stay in the default suite (the temporaries)
def test_after_a_kill_and_a_resume_tensorboard_holds_each_episode_once(tmp_path):
    """SIGKILL: no handler runs, so episodes past the last checkpoint are in the events file
    already; the resume writes them again, and TensorBoard keeps only the resumed ones."""
    import signal
    import time

    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run = tmp_path / "run"
    args = [*TINY, "train.episodes=40", "train.checkpoint_every=5"]
    proc = subprocess.Popen(
        [sys.executable, "train.py", *args, f"hydra.run.dir={run}"], cwd=ROOT,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if (run / "checkpoint.pt").exists() and len(list(run.glob("events.out.*"))) == 1:
            time.sleep(1.0)  # a few episodes past the checkpoint
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    resumed = run_cli("train.py", f"train.resume={run}", "train.episodes=40")
    assert resumed.returncode == 0, resumed.stderr
    events = EventAccumulator(str(run), size_guidance={"scalars": 0}).Reload()
    steps = [e.step for e in events.Scalars("accuracy/last100")]
    assert steps == list(range(1, 41))  # each episode once, in order
