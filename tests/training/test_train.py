"""train.py end to end: the real Hydra config, the real CLI in a subprocess, real event files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from pixelreach.training.config import register, validate
from pixelreach.training.finish import TIMINGS
from pixelreach.training.loop import NonFiniteError, train

ROOT = Path(__file__).resolve().parents[2]
# Shrunk far enough that a run takes a few seconds, still through every code path.
SMALL = ["+experiment=debug", "train.video_episodes=0"]
TAGS = [
    "accuracy/last100",
    "accuracy/cumulative",
    "accuracy/ma50",
    "episode/return",
    "episode/length",
    "episode/outcome_win",
    "episode/outcome_timeout",
    "episode/outcome_ground",
    "episode/outcome_wrong_contact",
    "train/exploration",
    "train/loss",
    "train/q_mean",
    "episode/final_distance",
    "episode/max_tip_speed",
]


def compose_cfg(*overrides: str):
    register()
    with initialize_config_dir(config_dir=str(ROOT / "pixelreach" / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def cli(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "train.py", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        **kw,
    )


def trained(run: Path, *args: str) -> dict:
    """Train through the CLI into ``run``; its results.json."""
    proc = cli(*args, f"hydra.run.dir={run}")
    assert proc.returncode == 0, proc.stderr
    return json.loads((run / "results.json").read_text())


def strip_volatile(results: dict) -> dict:
    """results.json less its timings and train.* config: what two runs of one seed share."""
    out = {k: v for k, v in results.items() if k not in TIMINGS}
    out["config"] = {**out["config"], "train": None}
    return out


def test_defaults_are_the_report_values():
    cfg = validate(compose_cfg())
    a = cfg.agent
    assert (a.optimizer, a.lr, a.replay_size, a.batch_size, a.gamma) == (
        "RMSprop",
        0.01,
        10000,
        8,
        0.9,
    )
    assert (a.eps_start, a.eps_end, a.eps_decay) == (0.9, 0.05, 200)
    assert (cfg.env.camera.width, cfg.env.camera.height, cfg.env.reward_k) == (64, 64, 10.0)
    assert cfg.env.objective == "arm" and cfg.env.reward == "report"


def test_top_level_overrides_reach_the_env_and_agent():
    cfg = validate(compose_cfg("lr=0.05", "objective=gripper", "seed=3", "reward=potential"))
    assert cfg.agent.lr == 0.05 and cfg.env.objective == "gripper" and cfg.seed == 3
    assert cfg.env.reward == "potential"
    report = validate(compose_cfg("+experiment=report", "lr=0.1"))
    assert report.agent.lr == 0.1  # the command line beats the preset


@pytest.mark.parametrize(
    "override, key",
    [
        ("lr=abc", "lr"),
        ("objective=bogus", "objective"),
        ("agent.batch_size=-4", "agent.batch_size"),
        ("agent.bogus=1", "agent.bogus"),
        ("env.dof=5", "env.dof"),
        ("reward=nope", "reward"),
        ("agent.optimizer=SGD", "agent.optimizer"),
        ("train.episodes=0", "train.episodes"),
    ],
)
def test_bad_override_fails_fast_naming_the_key(tmp_path, override, key):
    run_dir = tmp_path / "run"
    proc = cli(override, f"hydra.run.dir={run_dir}")
    assert proc.returncode != 0
    assert key in proc.stderr + proc.stdout
    assert "Traceback" not in proc.stderr
    assert not run_dir.exists()  # nothing half-written


def test_debug_run_writes_results_events_and_video(tmp_path):
    run_dir = tmp_path / "run"
    proc = cli("+experiment=debug", f"hydra.run.dir={run_dir}")
    assert proc.returncode == 0, proc.stderr
    results = json.loads((run_dir / "results.json").read_text())
    for key in (
        "episodes",
        "steps",
        "wall_seconds",
        "accuracy_last100",
        "accuracy_cumulative",
        "episodes_to_80",
        "episodes_to_90",
        "config",
    ):
        assert key in results
    assert results["episodes"] == 6 and results["steps"] > 6
    assert results["config"]["env"]["max_steps"] == 20
    assert (run_dir / "checkpoint.pt").is_file()
    assert len((run_dir / "episodes.csv").read_text().splitlines()) == 1 + 6
    assert list(run_dir.glob("greedy_0_*.mp4"))
    events = EventAccumulator(str(run_dir), size_guidance={"scalars": 0, "images": 0}).Reload()
    tags = events.Tags()
    for tag in TAGS:
        assert tag in tags["scalars"], tag
    assert len(events.Scalars("accuracy/last100")) == 6
    assert any(t.startswith("greedy/") for t in tags["images"])
    hparams = EventAccumulator(str(run_dir)).Reload().PluginTagToContent("hparams")
    assert "_hparams_/session_start_info" in hparams


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_a_two_camera_run_shows_both_views_in_its_strips_and_videos(tmp_path):
    """The 2-D task's frames are 6 channels (side + top): pictures show them side by side."""
    run_dir = tmp_path / "run"
    two_cameras = ("+experiment=debug", "train.episodes=1", "env.max_steps=8", "cameras=side_top")
    proc = cli(*two_cameras, "train.video_episodes=1", f"hydra.run.dir={run_dir}")
    assert proc.returncode == 0, proc.stderr
    assert (run_dir / "results.json").is_file() and list(run_dir.glob("greedy_0_*.mp4"))
    events = EventAccumulator(str(run_dir), size_guidance={"images": 0}).Reload()
    (strip,) = events.Images("greedy/episode_0")
    assert strip.height == 64 and strip.width % (2 * 64) == 0  # (side, top) per frame
    proc = subprocess.run(
        [sys.executable, "evaluate.py", f"checkpoint={run_dir}", "episodes=1", "video=true"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert len(list((run_dir / "eval").glob("clean_0_*.mp4"))) == 1


def small_cfg(**train):
    cfg = validate(compose_cfg(*SMALL, "env.max_steps=15", "train.episodes=4"))
    return replace(cfg, train=replace(cfg.train, **train))


def test_same_seed_same_results(tmp_path):
    a = train(small_cfg(), tmp_path / "a")
    b = train(small_cfg(), tmp_path / "b")
    assert strip_volatile(a) == strip_volatile(b)
    assert (tmp_path / "a" / "episodes.csv").read_text() == (
        tmp_path / "b" / "episodes.csv"
    ).read_text()


def test_max_minutes_ends_the_run_at_an_episodes_end_and_says_so(tmp_path):
    whole = train(small_cfg(), tmp_path / "whole")
    assert whole["stopped_by"] == "episodes" and whole["episodes"] == 4
    short = train(small_cfg(max_minutes=1e-9), tmp_path / "short")  # past it after one step
    assert short["stopped_by"] == "max_minutes" and short["episodes"] == 1
    first = [
        (tmp_path / r / "episodes.csv").read_text().splitlines()[:2] for r in ("whole", "short")
    ]
    assert first[0] == first[1]  # the same first episode, then the end
    assert (tmp_path / "short" / "checkpoint.pt").is_file()


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), 1e6])
def test_max_minutes_bounds(value):
    with pytest.raises(ValueError, match=rf"^train.max_minutes={value!r} must"):
        validate(compose_cfg(f"train.max_minutes={value}"))


def test_non_finite_loss_stops_without_writing_a_checkpoint(tmp_path, monkeypatch):
    from pixelreach.dqn import DQNAgent

    real = DQNAgent.learn

    def poisoned(self):
        out = real(self)
        return None if out is None else {**out, "loss": float("nan")}

    monkeypatch.setattr(DQNAgent, "learn", poisoned)
    with pytest.raises(NonFiniteError, match="no checkpoint was written before it"):
        train(small_cfg(), tmp_path)
    assert not (tmp_path / "checkpoint.pt").exists()  # the NaN state is not saved


@pytest.mark.slow
def test_interrupt_then_resume_equals_an_unbroken_run(tmp_path):
    args = [*SMALL, "train.episodes=12", "train.checkpoint_every=2", "seed=5"]
    whole = tmp_path / "whole"
    assert cli(*args, f"hydra.run.dir={whole}").returncode == 0

    broken = tmp_path / "broken"
    proc = subprocess.Popen(
        [sys.executable, "train.py", *args, f"hydra.run.dir={broken}"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 120
    while not (broken / "checkpoint.pt").exists() and time.time() < deadline:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGINT)  # Ctrl-C, somewhere in the middle of an episode
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err  # it really was interrupted, not finished
    assert "train.resume=" in err
    assert not (broken / "results.json").exists()

    resumed = cli(f"train.resume={broken}", "train.episodes=12", "train.video_episodes=0")
    assert resumed.returncode == 0, resumed.stderr
    a = json.loads((whole / "results.json").read_text())
    b = json.loads((broken / "results.json").read_text())
    assert strip_volatile(a) == strip_volatile(b)
    assert (whole / "episodes.csv").read_text() == (broken / "episodes.csv").read_text()


def test_torque_control_is_refused_for_the_dqn():
    with pytest.raises(ValueError, match="env.control"):
        validate(compose_cfg("env.control=torque"))


def test_the_dqn_reads_the_state_and_refuses_what_needs_frames():
    cfg = validate(compose_cfg("+experiment=task_2d", "env.obs=state"))
    assert (cfg.agent.kind, cfg.env.obs) == ("dqn", "state")
    for args, needle in [
        (["agent.frame_stack=2"], "agent.frame_stack=2 needs env.obs=pixels"),
        (["agent.augment_shift=2"], "agent.augment_shift=2 needs env.obs=pixels"),
        (["agent.use_lstm=true"], "agent.use_lstm=True needs env.obs=pixels"),
    ]:
        with pytest.raises(ValueError) as err:
            validate(compose_cfg("env.obs=state", *args))
        assert needle in str(err.value) and "\n" not in str(err.value)


def test_resume_from_nothing_is_one_line(tmp_path):
    missing = tmp_path / "no_such_run"
    proc = cli(f"train.resume={missing}")
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"error: no checkpoint at {missing}"
    assert not missing.exists()  # Hydra's would-be run dir is not left behind


def test_the_state_oracle_trains_on_the_2d_field_from_the_command_line(tmp_path):
    results = trained(
        tmp_path / "oracle",
        "+experiment=task_2d",
        "agent=dqn",
        "env.obs=state",
        "train.episodes=4",
        "train.eval_every=2",
        "train.eval_episodes=2",
        "train.video_episodes=0",
    )
    assert results["config"]["env"]["obs"] == "state" and results["episodes"] == 4
    assert results["eval_reach_rate"] is not None and len(results["eval_history"]) == 2


@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_sac_and_td3_from_a_state_refuse_what_needs_frames_or_a_longer_episode(kind):
    for args, needle in [
        (["agent.frame_stack=3"], "agent.frame_stack=3 needs env.obs=pixels"),
        (["agent.augment_shift=4"], "agent.augment_shift=4 needs env.obs=pixels"),
        (
            ["agent.n_step=60", "env.max_steps=50"],
            "agent.n_step=60 must be <= env.max_steps=50 (it spans agent steps of one episode)",
        ),
    ]:
        with pytest.raises(ValueError) as err:
            validate(compose_cfg(f"+experiment=reach_{kind}", *args))
        assert needle in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize(
    "preset, kind",
    [  # slow: the contract tests train SAC and TD3 from pixels in process in the default suite
        pytest.param("reach_sac_pixels", "sac", marks=pytest.mark.slow),
        pytest.param("reach_sac_pixels", "td3", marks=pytest.mark.slow),
        pytest.param("touch_sac_pixels", "sac", marks=pytest.mark.slow),
        pytest.param("touch_sac_pixels", "td3", marks=pytest.mark.slow),
    ],
)
def test_the_pixel_presets_train_from_the_command_line(tmp_path, preset, kind):
    results = trained(
        tmp_path / preset,
        f"+experiment={preset}",
        f"agent={kind}",
        "env.max_steps=10",
        "train.episodes=3",
        "train.eval_every=3",
        "train.eval_episodes=2",
        "agent.learning_starts=10",
        "agent.batch_size=4",
    )
    assert results["config"]["env"]["obs"] == "pixels" and results["episodes"] == 3
    assert results["config"]["agent"]["kind"] == kind and "eval_reach_rate" in results
