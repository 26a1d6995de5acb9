"""SAC and TD3 through the same CLI and runner as the DQN: the agent group, its errors, a real
run's outputs, exact resume, evaluation and a sweep over agents."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from pixelreach.cli import checks
from pixelreach.dqn import DQNConfig
from pixelreach.sac import SACConfig, TD3Config
from pixelreach.training.config import Config, register, validate
from pixelreach.training.evaluate import EvalConfig, evaluate
from pixelreach.training.loop import train
from pixelreach.training.progress import Episode

from .test_train import strip_volatile

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["+experiment=debug_sac", "train.video_episodes=0"]
TORQUE = ["env.control=torque", "env.obs=state"]


def compose_cfg(*overrides: str):
    register()
    with initialize_config_dir(config_dir=str(ROOT / "pixelreach" / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "train.py", *args], cwd=ROOT, capture_output=True, text=True, timeout=300
    )


# -- the schema ---------------------------------------------------------------------------------
@pytest.mark.parametrize("kind, cls, lr", [("sac", SACConfig, 3e-4), ("td3", TD3Config, 3e-4)])
def test_agent_group_builds_its_dataclass_with_its_default_lr(kind, cls, lr):
    cfg = validate(compose_cfg(f"agent={kind}", *TORQUE))
    assert isinstance(cfg.agent, cls) and cfg.agent.kind == kind
    assert cfg.lr == cfg.agent.lr == lr
    assert cfg.env.gamma == cfg.agent.gamma == 0.99  # agent.gamma drives env.gamma
    assert list(cfg.agent.hidden_sizes) == [256, 256]
    assert validate(compose_cfg(f"agent={kind}", *TORQUE, "lr=0.001")).agent.lr == 0.001
    assert validate(compose_cfg(f"agent={kind}", *TORQUE, "agent.gamma=0.9")).env.gamma == 0.9


def test_dqn_is_the_default_and_unchanged():
    cfg = validate(compose_cfg())
    assert isinstance(cfg.agent, DQNConfig) and cfg.agent.kind == "dqn"
    assert cfg.lr == cfg.agent.lr == 0.01
    assert validate(compose_cfg("lr=0.01", "objective=gripper")).env.objective == "gripper"
    assert validate(compose_cfg("agent=dqn", "+experiment=report", "lr=0.1")).agent.lr == 0.1


def test_python_configs_get_their_kind_and_round_trip():
    assert Config().agent.kind == "dqn"
    with pytest.raises(ValueError, match="env.control"):  # the DQN's pixels and moves
        Config(lr=3e-4, agent=SACConfig(gamma=0.9))
    torque = replace(Config().env, control="torque", obs="state", gamma=0.9)
    sac = Config(lr=3e-4, env=torque, agent=SACConfig(gamma=0.9))
    assert type(sac.agent) is SACConfig and sac.agent.kind == "sac"
    saved = asdict(validate(compose_cfg("agent=td3", *TORQUE)))
    assert type(Config.from_dict(saved).agent) is TD3Config
    old = asdict(Config())
    del old["agent"]["kind"]  # a config saved before the agent group
    assert Config.from_dict(old).agent.kind == "dqn"


def test_the_preset_for_reaching_composes():
    cfg = validate(compose_cfg("+experiment=reach_sac"))
    assert cfg.agent.kind == "sac" and (cfg.env.control, cfg.env.obs) == ("torque", "state")


@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_sac_and_td3_take_frames_with_torque_control(kind):
    cfg = validate(compose_cfg(f"agent={kind}", "env.control=torque", "agent.replay_size=10000"))
    assert cfg.agent.kind == kind and cfg.env.obs == "pixels"


BAD = [
    (["agent=sac"], "env.control='position' is for agent=dqn|dqn_original; agent=sac takes torque"),
    (["agent=td3", "env.control=torque", "agent.frame_stack=0"], "agent.frame_stack=0 must be"),
    (["agent=sac", "env.control=velocity", "env.obs=state"], "env.control='velocity'"),
    (["env.control=torque"], "env.control='torque' is for agent=sac|td3"),
    (["agent=sac", *TORQUE, "agent.tau=2"], "agent.tau=2.0 must be in (0, 1]"),
    (["agent=sac", *TORQUE, "agent.kind=td3"], "agent.kind='td3' is set by agent=sac"),
]


@pytest.mark.parametrize("args, needle", BAD)
def test_bad_agent_settings_name_the_key(args, needle):
    with pytest.raises(ValueError) as err:
        validate(compose_cfg(*args))
    assert needle in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize(
    "args, needle",
    [
        (BAD[0][0], BAD[0][1]),
        (["agent=ppo"], "agent='ppo' must be one of dqn, dqn_original, sac, td3"),
        (["-m", "agent=sac,ppo"], "agent='ppo' must be one of dqn, dqn_original, sac, td3"),
    ],
)
def test_bad_agent_input_is_one_line_and_nonzero(tmp_path, args, needle):
    run_dir = tmp_path / "run"
    proc = cli(*args, f"hydra.run.dir={run_dir}", f"hydra.sweep.dir={run_dir}")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0, proc.stderr
    assert proc.stderr.startswith("error: bad config: ") and needle in proc.stderr
    assert not run_dir.exists()


def test_bad_agent_choice_reads_only_the_agent_key():
    assert checks.bad_agent_choice(["agent=td3", "objective=x", "agent_x=1"]) is None
    assert "'x'" in checks.bad_agent_choice(["+agent=x"])


def test_episode_keeps_extra_learn_keys():
    ep = Episode()
    info = {"tip_speed": 0.1, "distance": 0.2}
    ep.add(1.0, info, {"loss": 1.0, "q_mean": 2.0, "alpha": 0.5, "entropy": 1.0})
    ep.add(1.0, info, {"loss": 3.0, "q_mean": 4.0, "alpha": 0.3})
    stats = ep.stats(info, 0.3)
    assert stats["exploration"] == 0.3 and stats["loss"] == 2.0
    assert stats["extras"] == {"alpha": 0.4, "entropy": 1.0}


# -- real runs ----------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_tiny_run_writes_results_events_and_checkpoint(tmp_path, kind):
    run_dir = tmp_path / "run"
    proc = cli("+experiment=debug_sac", f"agent={kind}", f"hydra.run.dir={run_dir}")
    assert proc.returncode == 0, proc.stderr
    results = json.loads((run_dir / "results.json").read_text())
    assert results["episodes"] == 6 and results["steps"] == 6 * 20
    assert results["config"]["agent"]["kind"] == kind
    assert (run_dir / "checkpoint.pt").is_file()
    assert list(run_dir.glob("greedy_0_*.mp4"))
    events = EventAccumulator(str(run_dir), size_guidance={"scalars": 0, "images": 0}).Reload()
    scalars = events.Tags()["scalars"]
    extra = ["train/alpha", "train/entropy"] if kind == "sac" else []
    for tag in ["train/exploration", "train/loss", "train/q_mean", "train/actor_loss", *extra]:
        assert tag in scalars, tag
    assert "train/epsilon" not in scalars
    exploration = [e.value for e in events.Scalars("train/exploration")]
    if kind == "td3":
        assert exploration == pytest.approx([0.1] * 6)
    else:  # alpha starts at 1 and is tuned down while the policy is near-uniform
        assert exploration[0] == pytest.approx(1.0) and exploration[-1] < 1.0
    assert any(t.startswith("greedy/") for t in events.Tags()["images"])


def small_cfg(kind: str, episodes: int):
    cfg = validate(compose_cfg(*SMALL, f"agent={kind}", "seed=3"))
    return replace(cfg, train=replace(cfg.train, episodes=episodes, checkpoint_every=episodes))


@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_resume_from_a_checkpoint_equals_an_unbroken_run(tmp_path, kind):
    whole = train(small_cfg(kind, 6), tmp_path / "whole")
    train(small_cfg(kind, 3), tmp_path / "broken")
    cfg = small_cfg(kind, 6)
    cfg = replace(cfg, train=replace(cfg.train, resume=str(tmp_path / "broken")))
    resumed = train(cfg, tmp_path / "broken")
    assert strip_volatile(whole) == strip_volatile(resumed)


@pytest.mark.slow
def test_sac_interrupted_mid_episode_resumes_exactly(tmp_path):
    args = [*SMALL, "train.episodes=6", "train.checkpoint_every=2", "seed=5"]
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
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    resumed = cli(f"train.resume={broken}", "train.episodes=6", "train.video_episodes=0")
    assert resumed.returncode == 0, resumed.stderr
    a = json.loads((whole / "results.json").read_text())
    b = json.loads((broken / "results.json").read_text())
    assert strip_volatile(a) == strip_volatile(b)
    assert (whole / "episodes.csv").read_text() == (broken / "episodes.csv").read_text()


def test_evaluate_reads_a_sac_checkpoint(tmp_path):
    run_dir = tmp_path / "run"
    train(small_cfg("sac", 2), run_dir)
    results = evaluate(EvalConfig(checkpoint=str(run_dir), episodes=2, sim_gap="mild", video=True))
    data = json.loads((run_dir / "eval_mild.json").read_text())
    assert data["episodes"] == 2 == sum(data["outcomes"].values())
    assert data["trained_with"]["control"] == "torque" and results["sim_gap"] == "mild"
    assert len(results["videos"]) == 2  # rendered views: a state vector is no picture


@pytest.mark.slow  # two joblib processes: ~30 s on 2 busy cores
def test_sweep_over_agents_runs_each(tmp_path):
    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "train.py", "-m", *SMALL, "train.episodes=2", "agent=sac,td3"]
        + [f"hydra.sweep.dir={sweep}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    kinds = sorted(
        json.loads(p.read_text())["config"]["agent"]["kind"] for p in sweep.glob("*/results.json")
    )
    assert kinds == ["sac", "td3"]
