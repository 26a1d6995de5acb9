"""Faults and edges of train.py and evaluate.py, through the real CLI: shared directories,
resumes of everything that is not a run, interrupts at odd moments, and bad values."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
import torch
import yaml
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from pixelreach.tools.jobs import read_job

ROOT = Path(__file__).resolve().parents[2]
TINY = ["+experiment=debug", "train.episodes=2", "env.max_steps=10", "train.video_episodes=0"]


def wait_for(path: Path, proc: subprocess.Popen, timeout: float = 120) -> None:
    deadline = time.time() + timeout
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.time() < deadline, f"{path} never appeared"
        time.sleep(0.02)


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A finished tiny run with one greedy video; tests copy it before changing anything."""
    run = tmp_path_factory.mktemp("finished") / "run"
    proc = subprocess.run(
        [sys.executable, "train.py", *TINY, "train.video_episodes=1", f"hydra.run.dir={run}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return run


def copy_run(run: Path, to: Path) -> Path:
    shutil.copytree(run, to, ignore=shutil.ignore_patterns("run.lock"))
    return to


# -------------------------------------------------- 1. two runs never share a directory


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_two_runs_started_together_get_their_own_directories(tmp_path, cli):
    procs = [cli.start("train.py", *TINY, cwd=tmp_path) for _ in range(2)]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    runs = sorted((tmp_path / "outputs" / "runs").iterdir())
    assert len(runs) == 2
    assert all((r / "results.json").is_file() for r in runs)


@pytest.mark.slow
def test_a_running_runs_directory_is_refused_and_left_alone(tmp_path, cli):
    run = tmp_path / "run"
    long = ["+experiment=debug", "train.episodes=500", "train.checkpoint_every=1"]
    first = cli.start("train.py", *long, "train.video_episodes=0", f"hydra.run.dir={run}")
    try:
        wait_for(run / "checkpoint.pt", first)
        record = (run / ".hydra" / "overrides.yaml").read_text()
        for args in ([f"train.resume={run}"], [*TINY, f"hydra.run.dir={run}"]):
            second = cli.run("train.py", *args)
            assert second.returncode == 2
            assert "in use by another pixelreach process" in cli.error(second)
        assert (run / ".hydra" / "overrides.yaml").read_text() == record
        assert not (run / ".hydra" / "resumes.log").exists()
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=120)
    assert first.returncode == 130


# -------------------------------------------------- 2. a resume keeps the run's record


@pytest.mark.slow
def test_a_resume_keeps_the_record_and_logs_itself(tmp_path, cli):
    run = tmp_path / "run"
    assert cli.run("train.py", *TINY, "seed=3", f"hydra.run.dir={run}").returncode == 0
    hydra = {p.name: p.read_text() for p in (run / ".hydra").iterdir()}
    resumed = cli.run("train.py", f"train.resume={run}", "train.episodes=3")
    assert resumed.returncode == 0, resumed.stderr
    assert {p.name: p.read_text() for p in (run / ".hydra").iterdir() if p.suffix == ".yaml"} == (
        hydra
    )
    log = (run / ".hydra" / "resumes.log").read_text().splitlines()
    assert len(log) == 1 and f"train.resume={run}" in log[0]
    assert json.loads((run / "results.json").read_text())["episodes"] == 3

    # a refused command, or a new run, pointed at the finished run changes nothing in it
    before = cli.tree(run)
    for args in (["lr=-1", f"hydra.run.dir={run}"], [*TINY, f"hydra.run.dir={run}"]):
        refused = cli.run("train.py", *args)
        assert refused.returncode == 2
        cli.error(refused)
    assert cli.tree(run) == before


@pytest.mark.slow  # five CLI runs: the default suite's longest test
def test_a_resume_keeps_its_train_settings_but_those_the_command_line_names(tmp_path, cli):
    run = tmp_path / "run"
    evals = ["train.eval_every=2", "train.eval_episodes=2", "train.curriculum=true"]
    assert cli.run("train.py", *TINY, *evals, f"hydra.run.dir={run}").returncode == 0

    def evaluated_at() -> list[int]:
        history = json.loads((run / "results.json").read_text())["eval_history"]
        return [episode for episode, *_ in history]

    # only the episode count named: the held-out evaluations go on every 2 episodes
    resumed = cli.run("train.py", f"train.resume={run}", "train.episodes=4")
    assert resumed.returncode == 0, resumed.stderr
    assert evaluated_at() == [2, 4]
    # a named key that breaks the run's own settings (its curriculum needs evaluations) is
    # refused by name before anything is written, the resume log included
    before = cli.tree(run)
    refused = cli.run("train.py", f"train.resume={run}", "train.episodes=6", "train.eval_every=0")
    assert refused.returncode == 2
    assert cli.error(refused).startswith("error: bad config: train.curriculum=True needs")
    assert cli.tree(run) == before
    # inside a sweep whose job is the run itself, the same resume fails that job, unlogged
    resumes = (run / ".hydra" / "resumes.log").read_text()
    in_sweep = [f"hydra.sweep.dir={tmp_path}", "hydra.sweep.subdir=run"]
    swept = cli.run("train.py", "-m", f"train.resume={run}", "train.eval_every=0", *in_sweep)
    assert "1 of 1 jobs failed: run (bad config: train.curriculum=True" in swept.stderr
    assert (run / ".hydra" / "resumes.log").read_text() == resumes
    assert read_job(run).status == "finished"  # the refusal changed nothing the study reads
    # named keys win over the run's own
    off_keys = ["train.eval_every=0", "train.curriculum=false"]
    off = cli.run("train.py", f"train.resume={run}", "train.episodes=6", *off_keys)
    assert off.returncode == 0, off.stderr
    assert evaluated_at() == [2, 4]


def test_a_finished_resume_removes_the_old_failure_and_the_study_trusts_newer_results(
    finished, tmp_path, cli
):
    run = copy_run(finished, tmp_path / "run")
    (run / "failed.json").write_text(json.dumps({"error": "interrupted at episode 1"}))
    os.utime(run / "failed.json", (1, 1))  # older than results.json
    assert read_job(run).status == "finished"  # the study prefers the newer results
    assert cli.run("train.py", f"train.resume={run}", "train.episodes=3").returncode == 0
    assert not (run / "failed.json").exists()


# -------------------------------------------------- 3. train.repeats resumes as a whole


@pytest.mark.slow
def test_a_repeats_run_resumes_from_its_parent(tmp_path, cli):
    run = tmp_path / "run"
    args = ["+experiment=debug", "train.repeats=2", "train.episodes=12", "train.checkpoint_every=1"]
    proc = cli.start("train.py", *args, "train.video_episodes=0", f"hydra.run.dir={run}")
    wait_for(run / "seed_1" / "checkpoint.pt", proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert f"train.resume={run}" in err and f"train.resume={run}/seed_1" not in err
    seed_0 = cli.tree(run / "seed_0")

    resumed = cli.run("train.py", f"train.resume={run}", "train.episodes=12")
    assert resumed.returncode == 0, resumed.stderr
    results = json.loads((run / "results.json").read_text())
    assert results["seeds"] == [0, 1] and results["episodes"] == 12
    assert sorted(p.name for p in run.glob("seed_*")) == ["seed_0", "seed_1"]
    assert not list(run.glob("seed_*/seed_*"))  # nothing nested
    assert cli.tree(run / "seed_0") == seed_0  # the finished seed was read, not run again
    assert json.loads((run / "seed_1" / "results.json").read_text())["episodes"] == 12


# -------------------------------------------------- 4. a resume of anything but a run


def _bundle(run: Path) -> dict:
    return torch.load(run / "checkpoint.pt", weights_only=True)


def _spoil(kind: str, finished: Path, target: Path) -> Path:
    """A resume target of the given kind, made under ``target``."""
    if kind in ("empty dir", "foreign dir"):
        target.mkdir()
        if kind == "foreign dir":
            (target / "notes.txt").write_text("someone else's\n")
            (target / "data").mkdir()
        return target
    if kind == "plain file":
        target.write_text("not a run\n")
        return target
    run = copy_run(finished, target)
    ckpt = run / "checkpoint.pt"
    data = ckpt.read_bytes()
    if kind == "zero bytes":
        ckpt.write_bytes(b"")
    elif kind == "truncated":
        ckpt.write_bytes(data[: len(data) // 2])
    elif kind == "random bytes":
        ckpt.write_bytes(os.urandom(4096))
    else:
        bundle = _bundle(run)
        if kind == "keys missing":
            del bundle["env"], bundle["rng"]
        elif kind == "config no longer validates":
            bundle["config"]["agent"]["gamma"] = 7.0
        elif kind == "network shape":
            bundle["config"]["env"]["camera"]["width"] = 48  # weights are for 64 pixels
        elif kind == "non-finite weights":
            weight = bundle["agent"]["online"][next(iter(bundle["agent"]["online"]))]
            weight[(0,) * weight.dim()] = float("nan")  # any layout (conv weights are NHWC)
        torch.save(bundle, ckpt)
    return run


BAD_TARGETS = {
    "zero bytes": "is not a readable checkpoint",
    "truncated": "is not a readable checkpoint",
    "random bytes": "train.resume=",  # unpickling noise fails one way or another
    "keys missing": "without env, rng",
    "config no longer validates": "agent.gamma=7.0",
    "network shape": "does not fit",
    "non-finite weights": "NaN or inf",
    "plain file": "train.resume=",
    "empty dir": "no checkpoint at",
    "foreign dir": "no checkpoint at",
}


@pytest.mark.parametrize("kind", BAD_TARGETS)
def test_a_resume_of_anything_but_a_run_is_one_line_and_writes_nothing(
    kind, finished, tmp_path, cli
):
    target = _spoil(kind, finished, tmp_path / "target")
    before = cli.tree(target)
    proc = cli.run("train.py", f"train.resume={target}")
    assert proc.returncode == 2
    assert BAD_TARGETS[kind] in cli.error(proc)
    assert target.exists() and cli.tree(target) == before


# -------------------------------------------------- 6. interrupts at any instant


@pytest.mark.parametrize("sig, delay", [("SIGINT", 0.3), ("SIGINT", 1.2), ("SIGTERM", 1.2)])
def test_an_interrupt_while_starting_up_is_one_line(sig, delay, tmp_path, cli):
    run = tmp_path / "run"
    proc = cli.start("train.py", *TINY, f"hydra.run.dir={run}")
    time.sleep(delay)
    proc.send_signal(getattr(signal, sig))
    proc.wait(timeout=120)
    line = cli.error(proc)
    assert proc.returncode == 130 and "interrupted" in line and "Traceback" not in line


def test_sigterm_while_training_checkpoints_in_one_line(tmp_path, cli):
    run = tmp_path / "run"
    args = ["+experiment=debug", "train.episodes=500", "train.checkpoint_every=1"]
    proc = cli.start("train.py", *args, f"hydra.run.dir={run}")
    wait_for(run / "checkpoint.pt", proc)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=120)
    assert proc.returncode == 130
    assert f"resume with train.resume={run}" in cli.error(proc)


@pytest.mark.slow
def test_an_interrupt_while_recording_videos_leaves_whole_files_and_images_once(tmp_path, cli):
    run = tmp_path / "run"
    args = ["+experiment=debug", "train.episodes=1", "env.max_steps=10", "train.video_episodes=2"]
    proc = cli.start("train.py", *args, f"hydra.run.dir={run}")
    deadline = time.time() + 120
    while not list(run.glob("greedy_0_*.mp4")):
        assert proc.poll() is None and time.time() < deadline, proc.communicate()
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=120)
    assert proc.returncode == 130
    assert "recording the greedy videos" in cli.error(proc)
    assert not list(run.glob(".*.part*")) and not (run / "results.json").exists()

    for _ in range(2):  # resume records them; a second resume of the finished run adds nothing
        resumed = cli.run("train.py", f"train.resume={run}", *args)
        assert resumed.returncode == 0, resumed.stderr
    events = EventAccumulator(str(run), size_guidance={"images": 0}).Reload()
    greedy = [t for t in events.Tags()["images"] if t.startswith("greedy/")]
    assert sorted(greedy) == ["greedy/episode_0", "greedy/episode_1"]
    assert all(len(events.Images(t)) == 1 for t in greedy)
    assert len(list(run.glob("greedy_*.mp4"))) == 2


# -------------------------------------------------- 8. evaluate refuses NaN weights


def test_evaluate_refuses_non_finite_weights(finished, tmp_path, cli):
    run = _spoil("non-finite weights", finished, tmp_path / "run")
    proc = cli.run("evaluate.py", f"checkpoint={run}", "episodes=2")
    assert proc.returncode == 2
    assert "NaN or inf" in cli.error(proc)
    assert not list(run.glob("eval_*.json"))


# -------------------------------------------------- 9-12. bad values, typos, directories

BAD_VALUES = [
    ("seed=-1", "seed=-1 must be a whole number in [0, "),
    ("seed=99999999999", "seed=99999999999 must be a whole number in [0, "),
    ("env.camera.width=28", "env.camera.width=28 must be >= 29"),
    ("env.target_x_range=[1.3,0.9]", "env.target_x_range=[1.3, 0.9] must be [lo, hi]"),
    ("env.target_x_range=[nan,1.0]", "env.target_x_range=[nan, 1.0] must be [lo, hi]"),
    ("env.target_x_range=[1.0]", "env.target_x_range=[1.0] must be [lo, hi]"),
    ("env.reward_alpha=nan", "env.reward_alpha=nan must be a finite number"),
    ("env.reward_alpha1=5", "env.reward_alpha1=5.0 must be in [-1000.0, 0.0]"),
    ("env.camera.eye=[1,2]", "env.camera.eye=[1.0, 2.0]"),
    ("env.camera.width=4096 env.camera.height=4096", "env.camera.width=4096"),
    ("env.ground_z=nan", "env.ground_z=nan must be a finite number"),
    ("env.ground_z=100", "env.ground_z=100.0 must be in [0.0, 1.7]"),
    ("env.joint_delta=inf", "env.joint_delta=inf must be a finite number"),
    ("env.camera.eye=[1.3,0,1.5] env.camera.target=[1.3,0,1.5]", "env.camera."),
    (
        "env.target_x=1e9",
        "env.target_x=1000000000.0 is outside the arm's reach: must be in [0.65, 1.5] m",
    ),
    ("env.target_x=nan", "env.target_x=nan must be a finite number"),
    ("env.reward_k=inf", "env.reward_k=inf must be a finite number"),
    ("agent.seq_len=1000", "agent.seq_len=1000 must be <= env.max_steps=100"),
    ("agent.gamma=nan", "gamma=nan must be a finite number"),
    ("agent.gama=0.5", "agent.gama=0.5 is not a key of the config"),
    ("+agent.gama=0.5", "agent.gama=0.5 is not a key of the config"),
    ("-m +agent.gama=0.5,0.9", "agent.gama='0.5,0.9' is not a key of the config"),
    ("agent.tau=0.01", "agent.tau=0.01 is not a key of the config"),  # SAC's, not the DQN's
]
if not torch.cuda.is_available():
    BAD_VALUES.append(("device=cuda", "device='cuda' needs a CUDA device"))


@pytest.mark.parametrize("args, expected", BAD_VALUES, ids=[a for a, _ in BAD_VALUES])
def test_every_bad_value_is_refused_naming_key_and_bound(args, expected, tmp_path, monkeypatch):
    """What train.py runs before Hydra, in this process (the CLI test below runs a few, the slow
    one every one)."""
    from pixelreach.cli import checks
    from pixelreach.training import config

    config.register()
    monkeypatch.chdir(tmp_path)
    with pytest.raises(checks.Refused) as err:
        checks.prepare([*args.split(), f"hydra.run.dir={tmp_path / 'run'}"])
    assert expected in str(err.value)
    assert "+" not in str(err.value).split("is not a key")[-1]  # no advice to add the typo
    assert os.listdir(tmp_path) == []


def test_a_key_of_the_agent_a_preset_chooses_is_accepted(tmp_path, monkeypatch):
    from pixelreach.cli import checks
    from pixelreach.training import config

    config.register()
    monkeypatch.chdir(tmp_path)
    argv = ["+experiment=reach_sac", "agent.tau=0.01", f"hydra.run.dir={tmp_path / 'r'}"]
    assert checks.prepare(argv)[:2] == argv[:2]  # SAC's key, SAC chosen by the preset


def _refused_through_the_cli(cases, tmp_path, cli) -> None:
    procs = []
    for k, (args, _) in enumerate(cases):
        out = tmp_path / str(k)
        argv = [*args.split(), f"hydra.run.dir={out}", f"hydra.sweep.dir={out}"]
        procs.append(cli.start("train.py", *argv, cwd=tmp_path))
    for proc, (args, expected) in zip(procs, cases, strict=True):
        proc.wait(timeout=300)
        assert proc.returncode == 2, args
        assert expected in cli.error(proc), args
    assert os.listdir(tmp_path) == []


CLI_SAMPLE = ("seed=-1", "+agent.gama=0.5", "env.reward_k=inf", "-m +agent.gama=0.5,0.9")


def test_bad_values_are_one_line_through_the_cli(tmp_path, cli):
    _refused_through_the_cli([c for c in BAD_VALUES if c[0] in CLI_SAMPLE], tmp_path, cli)


@pytest.mark.slow
def test_every_bad_value_is_one_line_through_the_cli(tmp_path, cli):
    _refused_through_the_cli(BAD_VALUES, tmp_path, cli)


def test_the_nan_stop_advises_a_lower_lr_only_without_a_likelier_cause(tmp_path, monkeypatch):
    from hydra import compose, initialize_config_module

    from pixelreach.dqn import DQNAgent
    from pixelreach.training.config import register, validate
    from pixelreach.training.loop import NonFiniteError, train

    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        composed = compose("config", overrides=TINY)

    real = DQNAgent.learn
    monkeypatch.setattr(
        DQNAgent, "learn", lambda self: (out := real(self)) and {**out, "loss": float("nan")}
    )
    cfg = validate(composed)
    with pytest.raises(NonFiniteError, match="try a lower lr"):
        train(cfg, tmp_path / "a")
    unclipped = replace(cfg, agent=replace(cfg.agent, grad_clip="none"))
    with pytest.raises(NonFiniteError, match="not clipped") as err:
        train(unclipped, tmp_path / "b")
    assert "lower lr" not in str(err.value)


@pytest.mark.parametrize("where", [".", "''"])
def test_the_current_directory_is_no_run_directory(where, tmp_path, cli):
    proc = cli.run("train.py", *TINY, f"hydra.run.dir={where}", cwd=tmp_path)
    assert proc.returncode == 2
    assert "is the current directory" in cli.error(proc)
    assert os.listdir(tmp_path) == []


def test_a_refused_config_leaves_no_parent_directories(tmp_path, cli):
    proc = cli.run("train.py", "lr=-1", f"hydra.run.dir={tmp_path}/x/a/b/c")
    assert proc.returncode == 2
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_results_and_episodes_get_the_umask(tmp_path, cli):
    run = tmp_path / "run"
    proc = cli.run("train.py", *TINY, f"hydra.run.dir={run}", preexec_fn=lambda: os.umask(0o022))
    assert proc.returncode == 0, proc.stderr
    for name in ("results.json", "episodes.csv", "checkpoint.pt"):
        assert (run / name).stat().st_mode & 0o777 == 0o644, name


# -------------------------------------------------- 15. TensorBoard


def test_curves_by_episode_and_by_agent_step_stable_image_tags_typed_hparams(finished):
    by_episode = EventAccumulator(str(finished), size_guidance={"scalars": 0}).Reload()
    by_step = by_episode  # one run directory, one TensorBoard run: the step curves' own tags
    assert not (finished / "by_step").exists()
    steps = [e.step for e in by_step.Scalars("by_step/accuracy/last100")]
    assert [e.step for e in by_episode.Scalars("accuracy/last100")] == [1, 2]
    assert steps[-1] == json.loads((finished / "results.json").read_text())["steps"]
    assert "by_step/episode/return" in by_step.Tags()["scalars"]
    assert by_episode.Tags()["images"] == ["greedy/episode_0"]

    from tensorboard.plugins.hparams import plugin_data_pb2

    content = by_episode.PluginTagToContent("hparams")["_hparams_/session_start_info"]
    hparams = plugin_data_pb2.HParamsPluginData.FromString(content).session_start_info.hparams
    assert "env.reward_alpha" not in hparams  # null: left out, not the string 'None'
    assert hparams["lr"].WhichOneof("kind") == "number_value"
    assert hparams["env.objective"].string_value == "arm"
    assert hparams["agent.use_lstm"].WhichOneof("kind") == "bool_value"


# -------------------------------------------------- 16. the README's commands, literally


@pytest.mark.slow
def test_a_relative_resume_works_with_chdir(tmp_path, cli):
    assert cli.run("train.py", *TINY, "hydra.run.dir=runs/a", cwd=tmp_path).returncode == 0
    proc = cli.run(
        "train.py", "train.resume=runs/a", "train.episodes=3", "hydra.job.chdir=true", cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads((tmp_path / "runs/a/results.json").read_text())["episodes"] == 3
    overrides = yaml.safe_load((tmp_path / "runs/a/.hydra/overrides.yaml").read_text())
    assert "train.resume=runs/a" not in overrides
