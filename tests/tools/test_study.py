"""Sweeps through the real CLI (joblib and submitit_local launchers), then the study command."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pixelreach.tools.jobs import read_job
from pixelreach.tools.study import main as study_main
from pixelreach.tools.study import summarise
from pixelreach.tools.study_figures import _members

ROOT = Path(__file__).resolve().parents[2]
TINY = ["+experiment=debug", "train.episodes=3", "env.max_steps=10", "train.video_episodes=0"]


def multirun(sweep_dir: Path, *args: str, base=TINY) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "train.py", "-m", *base, *args, f"hydra.sweep.dir={sweep_dir}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.slow  # a subprocess scenario of 8-15 s: the default suite's 5 minutes
def test_sweep_with_a_failing_point_is_summarised(tmp_path, capsys):
    sweep = tmp_path / "sweep"
    proc = multirun(sweep, "lr=0.01,0.001,-1", "seed=0")
    # the bad point did not stop the sweep, and the sweep's exit and last line say it failed
    assert proc.returncode == 1, proc.stderr
    last = proc.stderr.splitlines()[-1]
    assert last.startswith("error: 1 of 3 jobs failed: 2_") and "agent.lr=-1.0 must be > 0" in last
    jobs = sorted(p for p in sweep.iterdir() if p.is_dir())
    assert len(jobs) == 3
    assert sum((j / "results.json").is_file() for j in jobs) == 2
    failed = [j for j in jobs if (j / "failed.json").is_file()]
    assert (
        len(failed) == 1
        and "agent.lr" in json.loads((failed[0] / "failed.json").read_text())["error"]
    )

    table = tmp_path / "tables" / "lrs.json"
    assert study_main([str(sweep), "--table", str(table)]) == 0
    data = json.loads(table.read_text())  # the table's data, where --table said
    assert data["source"] == f"pixelreach-study {sweep} --table {table}" and len(data["rows"]) == 3
    with open(sweep / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["lr"] for r in rows] == ["0.01", "0.001", "-1"]  # one row per swept value
    assert [r["runs"] for r in rows] == ["1", "1", "0"]
    assert rows[2]["failed"] == "1"
    for row in rows[:2]:
        assert 0.0 <= float(row["mean_accuracy"]) <= 1.0
    md = (sweep / "study.md").read_text()
    assert "failed" in md and "agent.lr=-1.0 must be > 0" in md
    for png in ("accuracy_last100.png", "success_ma50.png"):
        assert (sweep / png).stat().st_size > 1000
    assert "| lr |" in capsys.readouterr().out


def test_table_writes_the_study_table_as_data_that_renders_it(tmp_path, monkeypatch):
    from docsgen import tables
    from pixelreach.tools import study, table_data

    rows = [
        {"lr": "0.1", "mean_accuracy": 0.0456, "runs": 5, "mean_episodes_to_80": None},
        {"lr": "0.01", "mean_accuracy": 0.7961, "runs": 5, "mean_episodes_to_80": 100.0},
    ]
    summary = {"rows": rows, "jobs": [], "missing": 0}
    md, _ = study.write_tables(summary, tmp_path)
    data = study.docs_table(summary, tmp_path)
    assert table_data.render_rows(data) == md.read_text().strip()
    # --table PATH: the data file where it was asked for, and a page that marks it renders it
    path = table_data.write(data, tmp_path / "data" / "lrs.json")
    assert json.loads(path.read_text())["rows"][0][1] == 0.0456
    page = tmp_path / "page.md"
    page.write_text("<!-- table:lrs -->\nstale\n<!-- /table:lrs -->\n")
    monkeypatch.setattr(tables, "DATA", tmp_path / "data")
    monkeypatch.setattr(tables, "pages", lambda: [page])
    tables.refresh()
    assert md.read_text().strip() in page.read_text()


@pytest.mark.slow  # 16 s of a second sweep; the default suite keeps the failing-point one
def test_study_names_unfinished_and_missing_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    assert multirun(sweep, "seed=0,1").returncode == 0
    jobs = sorted(p for p in sweep.iterdir() if p.is_dir())
    (jobs[1] / "results.json").unlink()  # as if that job were still running or was killed
    spec = (sweep / "multirun.yaml").read_text().replace("seed=0,1", "seed=0,1,2")
    (sweep / "multirun.yaml").write_text(spec)  # the grid promised a third job
    assert study_main([str(sweep)]) == 0
    md = (sweep / "study.md").read_text()
    assert "unfinished" in md and "1 job(s) of the grid have no directory" in md


def test_study_rejects_a_missing_directory(tmp_path, capsys):
    assert study_main([str(tmp_path / "nope")]) == 2
    assert "no such sweep directory" in capsys.readouterr().err


@pytest.mark.slow
def test_submitit_local_launcher_runs_a_grid(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    sweep = tmp_path / "sweep"
    proc = multirun(sweep, "hydra/launcher=submitit_local", "lr=0.01,0.001")
    assert proc.returncode == 0, proc.stderr
    results = [json.loads(p.read_text()) for p in sweep.glob("*/results.json")]
    assert sorted(r["config"]["lr"] for r in results) == [0.001, 0.01]


def test_held_out_evaluations_get_their_columns_and_curve(tmp_path):
    """Jobs written by hand (results.json with an eval history; no events, so no training
    curve): the eval columns and eval_reach_rate.png come from the evaluations alone."""
    sweep = tmp_path / "sweep"
    histories = {
        ("on", 0): [[25, 0.5, 1.0], [50, 0.9, 1.0]],
        ("on", 1): [[25, 0.9, 1.0], [50, 1.0, 1.0]],
        ("off", 0): [[25, 0.6, 1.0], [50, 0.4, 1.0]],  # its best is not its last
    }
    for k, ((stack, seed), history) in enumerate(histories.items()):
        job = sweep / str(k)
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- +stack={stack}\n- seed={seed}\n")
        first_90 = next((e for e, rate, _ in history if rate >= 0.9), None)
        results = {"accuracy_last100": 0.5, "eval_history": history}
        results |= {"eval_reach_rate": history[-1][1], "episodes_to_eval_90": first_90}
        (job / "results.json").write_text(json.dumps(results))
    assert study_main([str(sweep)]) == 0
    with open(sweep / "study.csv") as f:
        rows = {r["stack"]: r for r in csv.DictReader(f)}
    assert float(rows["on"]["mean_eval_reach_rate"]) == pytest.approx(0.95)
    assert rows["on"]["reached_eval_90"] == "2/2" and rows["off"]["reached_eval_90"] == "0/1"
    assert float(rows["on"]["mean_episodes_to_eval_90"]) == pytest.approx(37.5)
    assert float(rows["on"]["median_eval_reach_rate"]) == pytest.approx(0.95)
    assert rows["on"]["eval_range"] == "0.90-1.00" and rows["off"]["eval_range"] == "0.40-0.40"
    assert float(rows["on"]["median_best_eval"]) == pytest.approx(0.95)  # 0.9 and 1.0
    assert float(rows["off"]["median_best_eval"]) == pytest.approx(0.6)
    assert float(rows["off"]["median_last5_eval"]) == pytest.approx(0.5)  # both evaluations
    assert float(rows["on"]["median_last5_eval"]) == pytest.approx(0.825)  # 0.7 and 0.95
    assert (sweep / "eval_reach_rate.png").stat().st_size > 1000


def test_a_budget_reads_each_runs_last_evaluation_within_it(tmp_path, capsys):
    """--budget-minutes 30: the evaluation each run had begun by then; a run without the
    evaluations' times (from before they were kept) is left out and counted out."""
    sweep = tmp_path / "sweep"
    runs = {  # seed: (eval_history, eval_wall_seconds)
        0: ([[50, 0.5, 1.0], [100, 0.92, 1.0], [150, 1.0, 1.0]], [600.0, 1500.0, 1900.0]),
        1: ([[50, 0.2, 1.0], [100, 0.6, 1.0]], [1700.0, 1800.0]),  # 1800 s: within 30 min
        2: ([[50, 0.96, 1.0]], [1800.5]),  # after the budget: none within it counts as 0
        3: ([[50, 1.0, 1.0]], None),
    }
    for seed, (history, walls) in runs.items():
        job = sweep / str(seed)
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- seed={seed}\n")
        results = {"accuracy_last100": 0.5, "eval_history": history}
        results["eval_reach_rate"] = history[-1][1]
        if walls is not None:
            results["eval_wall_seconds"] = walls
        (job / "results.json").write_text(json.dumps(results))
    assert study_main([str(sweep), "--budget-minutes", "30"]) == 0
    with open(sweep / "study.csv") as f:
        (row,) = list(csv.DictReader(f))
    assert float(row["median_eval_at_30min"]) == pytest.approx(0.6)  # of 0.92, 0.6 and 0
    assert row["eval_at_30min_range"] == "0.00-0.92" and row["reached_eval_90_by_30min"] == "1/3"
    assert "median_eval_at_30min" not in summarise(sweep)["rows"][0]  # only when asked
    assert study_main([str(sweep), "--budget-minutes", "nan"]) == 2
    assert "--budget-minutes=nan must be > 0" in capsys.readouterr().err

    # --by-episode 100: the evaluations at training episodes up to 100, every run's, timed or not
    assert study_main([str(sweep), "--by-episode", "100"]) == 0
    with open(sweep / "study.csv") as f:
        (row,) = list(csv.DictReader(f))
    assert float(row["median_eval_at_ep100"]) == pytest.approx(0.94)  # of 0.92, 0.6, 0.96, 1
    assert row["eval_at_ep100_range"] == "0.60-1.00" and row["reached_eval_90_by_ep100"] == "3/4"
    # the last five by then: (0.5, 0.92), (0.2, 0.6), (0.96,), (1.0,)
    assert float(row["median_last5_at_ep100"]) == pytest.approx((0.71 + 0.96) / 2)
    assert float(row["median_last5_std_at_ep100"]) == pytest.approx((0.0 + 0.2) / 2)
    assert study_main([str(sweep), "--by-episode", "0"]) == 2
    assert "--by-episode=0 must be >= 1" in capsys.readouterr().err


def study_of(sweep, jobs: dict, default_config: str) -> list[dict]:
    """study.csv's rows for finished jobs {name: (overrides.yaml, group choices, config.yaml)}."""
    for name, (overrides, choices, config) in jobs.items():
        hydra = sweep / name / ".hydra"
        hydra.mkdir(parents=True)
        (hydra / "overrides.yaml").write_text(overrides)
        if choices:
            runtime = f"hydra:\n  runtime:\n    choices:\n      {choices}\n"
            (hydra / "hydra.yaml").write_text(runtime)
        (hydra / "config.yaml").write_text(config or default_config)
        (sweep / name / "results.json").write_text(json.dumps({"accuracy_last100": 0.5}))
    assert study_main([str(sweep)]) == 0
    with open(sweep / "study.csv") as f:
        return list(csv.DictReader(f))


def test_one_value_spelled_two_ways_is_one_group(tmp_path):
    """5000 named and 5000.0 recorded (or 1e3 and 1000.0) are one setting; train.progress only
    changes what a run prints, so it is no column even where some jobs named it."""
    jobs = {
        "a": ("- agent.eps_decay=5000\n- train.progress=false\n- seed=0\n", None, None),
        "b": ("- seed=1\n", None, None),
        "c": ("- agent.eps_decay=1e3\n- seed=2\n", None, "agent: {eps_decay: 1000.0}"),
    }
    rows = study_of(tmp_path / "sweep", jobs, default_config="agent: {eps_decay: 5000.0}")
    assert {r["agent.eps_decay"]: r["runs"] for r in rows} == {"5000": "2", "1000": "1"}
    assert "train.progress" not in rows[0]
    assert study_main([str(tmp_path / "sweep"), "--ignore", "agent.eps_decay"]) == 0
    with open(tmp_path / "sweep" / "study.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1 and rows[0]["runs"] == "3" and "agent.eps_decay" not in rows[0]


def test_a_job_that_named_no_value_is_grouped_by_the_one_it_ran_with(tmp_path):
    """Runs of different commands in one directory: a preset's run that named no cameras (its
    group choice is in hydra.yaml) and those that named no agent.gamma or agent.dueling (in
    config.yaml) join the runs that named the same values."""
    sweep = tmp_path / "sweep"
    both = "agent: {gamma: 0.95, dueling: false}"  # d named neither
    jobs = {
        "a": ("- cameras=side\n- seed=0\n- agent.gamma=0.95\n", None, None),
        "b": ("- cameras=side_top\n- seed=0\n- agent.gamma=0.95\n", None, None),
        "c": ("- seed=1\n- agent.gamma=0.95\n", "cameras: side_top", None),
        "d": ("- cameras=side\n- seed=1\n", "cameras: side", both),
        "e": ("- cameras=side\n- seed=2\n- agent.gamma=0.95\n- agent.dueling=true\n", None, None),
    }
    rows = study_of(sweep, jobs, default_config="agent: {dueling: false}")
    # dueling: named true by e alone, false as the others ran (a bool as a command line writes it)
    runs = {(r["cameras"], r["agent.dueling"]): r["runs"] for r in rows}
    assert runs == {("side", "false"): "2", ("side_top", "false"): "2", ("side", "true"): "1"}
    assert "agent.gamma" not in rows[0]  # 0.95 for every job: not a swept key
    summary = summarise(sweep)  # and the figures' curves are drawn over the same groups
    members = _members(summary, ("false", "side_top"))  # keys: agent.dueling, cameras
    assert sorted(j.path.name for j in members) == ["b", "c"]


def test_runs_that_ran_with_the_same_config_are_one_group_however_they_named_it(tmp_path):
    """A preset named by some runs and spelled out value by value by others is one setting, as
    their recorded configs show (the seed aside): no column for the preset's name. A key whose
    values changed the config keeps its column."""
    side = "agent: {gamma: 0.95, dueling: true}\nenv: {cameras: [side]}\nseed: %d"
    top = "agent: {gamma: 0.95, dueling: true}\nenv: {cameras: [side, top]}\nseed: 0"
    strong = "learner: strong\n      cameras: "
    jobs = {
        "a": ("- agent.gamma=0.95\n- agent.dueling=true\n- seed=0\n", "cameras: side", side % 0),
        "b": ("- +learner=strong\n- seed=1\n", strong + "side", side % 1),
        "c": ("- +learner=strong\n- cameras=side_top\n- seed=0\n", strong + "side_top", top),
    }
    rows = study_of(tmp_path / "sweep", jobs, default_config="")
    assert [(r["cameras"], r["runs"]) for r in rows] == [("side", "2"), ("side_top", "1")]
    assert not {"learner", "agent.gamma", "agent.dueling"} & set(rows[0])
    # where the preset's values differ from those spelled out, its name keeps its column
    jobs["b"] = (jobs["b"][0], jobs["b"][1], side.replace("0.95", "0.9") % 1)
    rows = study_of(tmp_path / "sweep2", jobs, default_config="")
    assert len(rows) == 3 and "learner" in rows[0]


@pytest.mark.parametrize(
    "exit_code, status", [(2, "finished"), (1, "failed"), (130, "failed")], ids=str
)
def test_a_refused_resume_leaves_a_finished_run_finished(tmp_path, exit_code, status):
    """A newer failed.json hides the results, unless the job was refused before it ran (exit 2,
    bad input or a locked run): then the run it named is as it was."""
    run = tmp_path / "run"
    (run / ".hydra").mkdir(parents=True)
    (run / "results.json").write_text(json.dumps({"episodes": 3, "accuracy_last100": 1.0}))
    failure = {"error": "bad config: ...", "exit_code": exit_code}
    (run / "failed.json").write_text(json.dumps(failure))
    os.utime(run / "results.json", (1, 1))  # the failure came after the results
    job = read_job(run)
    assert job.status == status
    assert (job.results is not None) == (status == "finished")
