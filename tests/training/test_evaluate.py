"""evaluate.py on a real (tiny) training run: its JSON, clean and on the sim gap, and its errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from pixelreach.training.evaluate import EvalConfig, EvalError, cli, evaluate

ROOT = Path(__file__).resolve().parents[2]
KEYS = {
    "reach_rate",
    "mean_final_distance",
    "max_tip_speed",
    "mean_episode_length",
    "outcomes",
    "sim_gap",
    "episodes",
    "checkpoint",
}


def run(script: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, script, *args], cwd=ROOT, capture_output=True, text=True, timeout=300
    )


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """A real debug training run: 6 episodes of at most 10 steps."""
    path = tmp_path_factory.mktemp("evaluate") / "run"
    proc = run(
        "train.py",
        "+experiment=debug",
        "train.video_episodes=0",
        "env.max_steps=10",
        f"hydra.run.dir={path}",
    )
    assert proc.returncode == 0, proc.stderr
    return path


def test_cli_writes_clean_json_and_video(run_dir):
    proc = run("evaluate.py", f"checkpoint={run_dir}", "episodes=3", "video=true")
    assert proc.returncode == 0, proc.stderr
    data = json.loads((run_dir / "eval_clean.json").read_text())
    assert data.keys() >= KEYS
    assert data["sim_gap"] == "none" and data["episodes"] == 3
    assert sum(data["outcomes"].values()) == 3
    assert data["reach_rate"] == data["outcomes"]["win"] / 3
    assert 1 <= data["mean_episode_length"] <= 10  # env.max_steps of the run
    assert f"reach rate {data['reach_rate']:.1%}" in proc.stdout
    videos = sorted((run_dir / "eval").glob("clean_*.mp4"))
    assert len(videos) == 3 and all(v.stat().st_size > 0 for v in videos)
    assert list((run_dir / "eval").glob("events.out.tfevents.*"))
    assert not (ROOT / "evaluate.log").exists()  # nothing written outside the run


def test_sim_gap_true_writes_the_default_preset_json(run_dir):
    results = evaluate(
        EvalConfig(checkpoint=str(run_dir / "checkpoint.pt"), episodes=4, sim_gap=True)
    )
    data = json.loads((run_dir / "eval_default.json").read_text())
    assert data["sim_gap"] == "default" == results["sim_gap"]
    assert data["sim_gap_values"]["latency"] == 1 and data["sim_gap_values"]["gain"] == 0.8
    assert sum(data["outcomes"].values()) == 4
    assert data["trained_with"]["sim_gap"] is None  # the run was trained clean


def test_bad_preset_is_one_line_and_nonzero(run_dir):
    proc = run("evaluate.py", f"checkpoint={run_dir}", "sim_gap=bogus")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0
    assert "sim_gap='bogus' must be false, true or a preset: " in proc.stderr
    assert "harsh" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (run_dir / "eval_bogus.json").exists()


@pytest.mark.parametrize(
    "arg, named",
    [("epsilon=abc", "epsilon=abc"), ("episodes=1.5", "episodes=1.5"), ("bogus=1", "'bogus'")],
)
def test_a_bad_override_is_one_line_before_hydra_starts(run_dir, arg, named):
    before = sorted(p.name for p in run_dir.iterdir())
    proc = run("evaluate.py", f"checkpoint={run_dir}", arg)
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: bad config: ") and proc.stderr.count("\n") == 1
    assert named in proc.stderr
    assert sorted(p.name for p in run_dir.iterdir()) == before


def test_bad_checkpoint_path_is_named(tmp_path, capsys):
    missing = tmp_path / "no_such_run"
    with pytest.raises(SystemExit) as exc:
        cli(OmegaConf.structured(EvalConfig(checkpoint=str(missing))))
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: checkpoint=") and str(missing) in err and err.count("\n") == 1
    not_a_checkpoint = tmp_path / "notes.pt"
    not_a_checkpoint.write_text("hello")
    with pytest.raises(EvalError, match="not a readable checkpoint"):
        evaluate(EvalConfig(checkpoint=str(not_a_checkpoint)))


def test_human_render_without_a_display_is_one_clear_error(run_dir, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(EvalError, match="render=human: .*DISPLAY is not set"):
        evaluate(EvalConfig(checkpoint=str(run_dir), episodes=1, render="human"))


def test_a_robot_default_changed_since_the_run_is_not_another_run(run_dir, monkeypatch):
    """A key the run left null (env.max_torque: the robot's) took the default of its day, which
    its checkpoint holds; a later default is no sign of another run's checkpoint."""
    from pixelreach.cli import resume
    from pixelreach.sim import ROBOTS
    from pixelreach.training.policy import load

    own = load(run_dir).cfg
    monkeypatch.setattr(ROBOTS["udacity"], "max_torque", 25.0)  # a later release's default
    assert resume.run_config(run_dir).env.max_torque == 25.0 != own.env.max_torque
    assert resume.not_this_runs(own, run_dir) is None
    other = OmegaConf.to_object(OmegaConf.structured(own))
    other.seed += 1  # a key the run set: still another run's
    assert "seed=1" in resume.not_this_runs(other, run_dir)
