"""The hyperparameter searches of +experiment=tune: each sampler from one override, through the
real CLI and Hydra's Optuna sweeper; the PSO sampler's glue; a search stopped with Ctrl-C."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pixelreach.tools.reproduce import SEEDS
from pixelreach.tools.study import main as study_main

pytest.importorskip("hydra_plugins.hydra_optuna_sweeper")
optuna = pytest.importorskip("optuna")
pytest.importorskip("nevergrad")

from pixelreach.training.pso import PSOSampler, from_unit, parse_space  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
# tune's search with debug's sizes (a second experiment added under another name) and 2 episodes
SMALL = ["+experiment=tune", "+experiment@_global_=debug", "train.episodes=2", "env.max_steps=10"]
SMALL += ["train.video_episodes=0", "train.progress=false"]


def search(sweep: Path, *args: str, **popen) -> subprocess.CompletedProcess | subprocess.Popen:
    command = [sys.executable, "train.py", "-m", *SMALL, *args, f"hydra.sweep.dir={sweep}"]
    if popen:
        return subprocess.Popen(command, cwd=ROOT, text=True, **popen)
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("sampler", ["pso", "cmaes", "tpe"])
def test_a_two_trial_search_of_each_sampler(tmp_path, sampler):
    """In-process jobs (the basic launcher) keep it cheap; the launcher is Hydra's concern."""
    sweep = tmp_path / sampler
    repeats = 2 if sampler == "pso" else 1
    proc = search(
        sweep,
        f"hydra/sweeper/sampler={sampler}",
        "hydra.sweeper.n_trials=2",
        "hydra/launcher=basic",
        f"train.repeats={repeats}",
    )
    assert proc.returncode == 0, proc.stderr
    log = proc.stdout + proc.stderr
    expected = {"pso": "PSOSampler", "cmaes": "CmaEsSampler", "tpe": "TPESampler"}[sampler]
    assert f"Sampler: {expected}" in log
    trials = [json.loads((sweep / str(n) / "results.json").read_text()) for n in (0, 1)]
    for trial in trials:  # the score: the mean of the trial's seeds, all from the search's range
        if repeats == 1:
            assert trial["config"]["seed"] == 1000
            continue
        assert trial["seeds"] == list(range(1000, 1000 + repeats))
        per_seed = trial["accuracy_last100_per_seed"]
        assert trial["accuracy_last100"] == pytest.approx(sum(per_seed) / len(per_seed))
    best = (sweep / "optimization_results.yaml").read_text()
    assert "best_params" in best and "agent.use_lstm" in best and "env.reward_beta" in best
    overrides = [(sweep / str(n) / ".hydra" / "overrides.yaml").read_text() for n in (0, 1)]
    assert overrides[0] != overrides[1]  # two points of the space, not one twice


def test_the_search_seeds_never_meet_the_evaluation_seeds():
    from hydra import compose, initialize_config_module

    from pixelreach.training.config import register

    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        cfg = compose("config", overrides=["+experiment=tune"])
    searched = set(range(cfg.seed, cfg.seed + cfg.train.repeats))
    assert searched == {1000, 1001, 1002}
    assert not searched & {int(s) for s in SEEDS.split(",")}


def test_each_distribution_maps_the_unit_interval_onto_its_values():
    space = parse_space(
        {
            "lr": "tag(log, interval(0.001, 0.1))",
            "agent.eps_decay": "int(interval(50, 1000))",
            "agent.batch_size": "choice(8, 16, 32)",
            "agent.gamma": "interval(0.8, 0.999)",
            "train.episodes": "200",  # a fixed value: not searched
        }
    )
    assert list(space) == ["lr", "agent.eps_decay", "agent.batch_size", "agent.gamma"]
    lr, decay, batch, gamma = space.values()
    assert from_unit(lr, 0.0) == pytest.approx(0.001) and from_unit(lr, 1.0) == pytest.approx(0.1)
    assert from_unit(lr, 0.5) == pytest.approx(0.01)  # the middle of a log scale
    assert from_unit(decay, 0.5) == 525 and isinstance(from_unit(decay, 0.3), int)
    assert [from_unit(batch, u) for u in (0.0, 0.34, 0.99, 1.0)] == [8, 16, 32, 32]
    assert from_unit(gamma, 2.0) == 0.999 and from_unit(gamma, -1.0) == 0.8  # clipped


def test_the_swarm_is_told_every_trial_and_closes_in_on_the_optimum():
    sampler = PSOSampler({"x": "interval(-2.0, 2.0)", "y": "interval(-2.0, 2.0)"}, seed=0)
    study = optuna.create_study(direction="maximize", sampler=sampler)
    optuna.logging.set_verbosity(optuna.logging.WARNING)

    def score(trial):
        x, y = trial.suggest_float("x", -2.0, 2.0), trial.suggest_float("y", -2.0, 2.0)
        if trial.number == 3:
            return math.nan  # a failed trial: told as the worst, the search goes on
        return -((x - 0.5) ** 2) - (y + 1.0) ** 2

    study.optimize(score, n_trials=80)
    assert sampler._swarm.num_tell == 80  # each trial's particle, the failed one included
    assert study.best_value > -0.01  # within 0.1 of (0.5, -1) on a 4 x 4 square
    first = max(t.value for t in study.trials[:8] if t.value is not None)
    assert study.best_value > first  # the swarm moved on from its first positions


@pytest.mark.slow  # ~15 s of a joblib search (the real launcher: the signal's path is its)
def test_a_search_stopped_with_ctrl_c_keeps_its_finished_trials(tmp_path):
    """SIGINT to the whole process group, as Ctrl-C sends it, once the first trial finished."""
    sweep = tmp_path / "stopped"
    proc = search(
        sweep,
        "hydra/sweeper/sampler=pso",
        "hydra.sweeper.n_trials=4",
        "hydra.sweeper.n_jobs=1",
        "train.episodes=4",
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    deadline = time.monotonic() + 240
    while not (sweep / "0" / "results.json").is_file() and proc.poll() is None:
        assert time.monotonic() < deadline, "the first trial did not finish"
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, stderr = proc.communicate(timeout=240)
    assert proc.returncode == 130, stderr
    assert stderr.splitlines()[-1].startswith("error: sweep stopped;")
    finished = json.loads((sweep / "0" / "results.json").read_text())
    assert "best_value" in (sweep / "optimization_results.yaml").read_text()  # Optuna's record
    # the study reads it as it reads a finished search: the finished trials in the table, the
    # others named, and exit 0
    assert study_main([str(sweep)]) == 0
    with open(sweep / "study.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["runs"] == "1"]
    assert float(rows[0]["mean_accuracy"]) == pytest.approx(finished["accuracy_last100"])
    trials = sorted(p.name for p in sweep.iterdir() if (p / ".hydra").is_dir())
    done = [t for t in trials if (sweep / t / "results.json").is_file()]
    assert len(rows) == len(done) >= 1 and len(trials) == 4
    md = (sweep / "study.md").read_text()
    assert all(f"- {t}: " in md for t in trials if t not in done)
