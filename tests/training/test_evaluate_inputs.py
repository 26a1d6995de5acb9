"""evaluate.py's inputs, checked as train's are: a placements file by its task's own schema,
every argument within its bound, the checkpoint against its run's own record, and a run still
going left alone. Each refusal is one line naming the key and its bound, exit 2, and nothing
written."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
import time

import pytest
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf

from pixelreach.cli import checks
from pixelreach.cli.app import check_evaluate
from pixelreach.training import evaluate as ev
from pixelreach.training.config import register, validate
from pixelreach.training.loop import train

from .conftest import one_line_error, run_cli, tree
from .test_contract import tiny_cfg, tiny_overrides

# The report's 2-D field: the tube anywhere in an annulus about the turning base.
FIELD = ["env.target_placement=annulus", "env.dof=3"]


def with_record(cfg, run_dir) -> None:
    """The record of its start that Hydra writes beside a run (.hydra/config.yaml)."""
    (run_dir / ".hydra").mkdir()
    OmegaConf.save(OmegaConf.structured(cfg), run_dir / ".hydra" / "config.yaml")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict:
    """A finished tiny DQN run on the 2-D field, with its record, and a tiny SAC run."""
    root = tmp_path_factory.mktemp("inputs")
    register()
    ev.register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        field = validate(compose("config", overrides=tiny_overrides("dqn", 1, "state") + FIELD))
    train(field, root / "field")
    with_record(field, root / "field")
    train(tiny_cfg("sac", episodes=1), root / "sac")
    return {"field": root / "field", "sac": root / "sac"}


def refused(capsys, run_dir, **args) -> str:
    """evaluate's one line for ``args``, after checking it exits 2 and leaves the run as it was."""
    before = tree(run_dir)
    with pytest.raises(SystemExit) as exit_:
        ev.cli(OmegaConf.structured(ev.EvalConfig(checkpoint=str(run_dir), **args)))
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1, err
    assert tree(run_dir) == before
    return err.strip()


@pytest.mark.parametrize(
    "placement, named",
    [
        ({"bogus": 1.0}, "[1].bogus=1.0 is not a placement key of env.task=tube"),
        ({"target_x": 1.0}, "[1].target_x=1.0 is not a placement key"),  # the line's, not its
        ({"goal_radius": 1.0}, "[1].goal_radius=1.0 is not a placement key"),  # another task's
        ({"target_radius": 100.0}, "[1].target_radius=100.0 is outside the arm's reach"),
        ({"target_radius": -1.0}, "[1].target_radius=-1.0 is outside the arm's reach"),
        ({"target_radius": math.nan}, "[1].target_radius=nan must be a finite number"),
        ({"target_radius": "far"}, "[1].target_radius='far' must be a finite number"),
        ({"target_angle": 7.0}, "[1].target_angle=7.0 is outside the base's turn"),
        ({"angles": [0.0, 9.0, 0.0]}, "[1].angles=[0.0, 9.0, 0.0] must be 3 joint angles"),
    ],
)
def test_a_placement_outside_its_tasks_schema_is_one_line(runs, capsys, tmp_path, placement, named):
    path = tmp_path / "placements.json"
    path.write_text(json.dumps([{"target_radius": 1.0}, placement]))  # the second is bad
    line = refused(capsys, runs["field"], placements=str(path))
    assert line.startswith(f"error: placements={path}: [1].") and named in line


def test_a_placement_file_within_the_schema_plays_and_its_json_holds_no_nan(runs, tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps([{"target_radius": 1.1, "target_angle": None}, {}]))
    ev.evaluate(ev.EvalConfig(checkpoint=str(runs["field"]), placements=str(path)))
    text = (runs["field"] / "eval_clean_mine.json").read_text()

    def no_constant(name):
        raise AssertionError(f"{name} in the results")

    data = json.loads(text, parse_constant=no_constant)
    assert data["episodes"] == 2 and data["per_episode"][0]["placement"]["target_radius"] == 1.1


@pytest.mark.parametrize(
    "arg, line",
    [
        ("sim_gap=[mild]", "sim_gap=['mild'] must be false, true or a preset: none"),
        ("episodes=1000000000000", "episodes=1000000000000 must be a whole number in [1, "),
        ("seed=-5", "seed=-5 must be a whole number in [0, "),
        ("epsilon=nan", "epsilon=nan must be a finite number"),
        ("device=tpu", "device='tpu' must be one of auto, cpu, cuda"),
        ("placements=''", "placements='' must be"),
    ],
)
def test_an_argument_out_of_its_bound_is_one_line_before_hydra(runs, arg, line):
    ev.register()
    with pytest.raises(checks.Refused) as err:
        check_evaluate([f"checkpoint={runs['field']}", arg])
    assert str(err.value).startswith(f"bad config: {line}")
    assert "\n" not in str(err.value)


def test_a_list_for_the_sim_gap_is_one_line_through_the_command_line(runs):
    before = tree(runs["field"])
    proc = run_cli("evaluate.py", f"checkpoint={runs['field']}", "sim_gap=[mild]")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert one_line_error(proc).startswith("error: bad config: sim_gap=['mild'] must be false")
    assert tree(runs["field"]) == before


def test_another_runs_checkpoint_in_a_runs_dir_is_refused_as_a_resume_refuses_it(
    runs, capsys, tmp_path
):
    mixed = tmp_path / "mixed"
    shutil.copytree(runs["field"], mixed)
    shutil.copyfile(runs["sac"] / "checkpoint.pt", mixed / "checkpoint.pt")
    line = refused(capsys, mixed, episodes=1)
    assert "its checkpoint is another run's: agent.kind='sac' where this directory's run" in line


def test_a_run_still_going_is_not_scored_under_its_feet(runs, capsys, tmp_path):
    """Its run.lock held by a live process: the checkpoint would be replaced mid-evaluation."""
    live = tmp_path / "live"
    shutil.copytree(runs["field"], live)
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(live / "run.lock")], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        line = refused(capsys, live, episodes=1)
        assert "its run is still going (another process holds its run.lock)" in line
    finally:
        holder.kill()
        holder.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and ev.resume.is_held_elsewhere(live):
        time.sleep(0.05)
    assert ev.evaluate(ev.EvalConfig(checkpoint=str(live), episodes=1))["episodes"] == 1


HOLD = """
import fcntl, os, sys, time
fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT)
fcntl.flock(fd, fcntl.LOCK_EX)
print("held", flush=True)
time.sleep(60)
"""
