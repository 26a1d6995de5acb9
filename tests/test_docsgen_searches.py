"""docsgen.searches reads a search's trials as Hydra's Optuna sweeper leaves them: the trial
directories in number order, a trial that did not finish without a score, the best trial the
first of the highest scores, and the figure drawn from the trials' table alone."""

from __future__ import annotations

import json

import yaml

from docsgen import searches


def make_search(root, scores, sampler="pixelreach.training.pso.PSOSampler"):
    """A search directory: one trial a score (None: it did not finish), its seeds' results."""
    for number, score in enumerate(scores):
        trial = root / str(number)
        (trial / ".hydra").mkdir(parents=True)
        lstm = f"agent.use_lstm={number % 2 == 1}"
        overrides = [f"lr={0.001 * (number + 1)}", lstm, "+experiment=tune", "train.max_minutes=3"]
        (trial / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(overrides))
        params = {"lr": "tag(log, interval(0.001, 0.1))", "agent.use_lstm": "choice(false, true)"}
        ran = {
            "hydra": ["hydra.sweeper.n_trials=3", "hydra.sweep.dir=/tmp/x", "hydra.mode=MULTIRUN"],
            "task": [*overrides[:2], "+experiment=tune", "train.max_minutes=3"],
        }
        sweeper = {"sampler": {"_target_": sampler}, "params": params}
        hydra = {"hydra": {"sweeper": sweeper, "overrides": ran}}
        (trial / ".hydra" / "hydra.yaml").write_text(yaml.safe_dump(hydra))
        if score is None:
            continue
        for k, seed in enumerate((1000, 1001)):
            (trial / f"seed_{seed}").mkdir()
            stopped = "max_minutes" if number == 1 and k == 0 else "episodes"
            seed_results = {
                "stopped_by": stopped,
                "accuracy_last100": score,
                "steps_per_second": 100 if number % 2 else 1000,
                "wall_seconds": 60 * (k + 1),
                "episodes": 200,
            }
            (trial / f"seed_{seed}" / "results.json").write_text(json.dumps(seed_results))
        results = {"accuracy_last100": score, "episodes": 200, "seeds": [1000, 1001]}
        (trial / "results.json").write_text(json.dumps(results))
    return root


def test_trials_are_read_in_number_order_with_the_unfinished_unscored(tmp_path):
    search = make_search(tmp_path / "pso", [0.5, 0.9, None] + [0.1] * 8 + [0.9])
    found = searches.trials(search)
    assert [t["number"] for t in found] == list(range(12))  # 10 and 11 after 9, not after 1
    assert found[2]["score"] is None and found[1]["cut"] == 1 and found[0]["cut"] == 0
    assert found[0]["overrides"] == ["lr=0.001", "agent.use_lstm=False"]  # the searched keys
    top = searches.best([t for t in found if t["score"] is not None])
    assert top["number"] == 1  # the first of the two 0.9s
    assert searches.sampler_of(search) == "pso"
    assert searches.command_of(search) == (  # the trial's own values left out
        "python train.py -m +experiment=tune train.max_minutes=3 hydra.sweeper.n_trials=3 "
        "hydra.sweep.dir=runs/search_pso"
    )


def test_the_trials_table_and_the_best_table(tmp_path):
    pso = make_search(tmp_path / "pso", [0.5, 0.9, None])
    tpe = make_search(tmp_path / "tpe", [0.2], sampler="optuna.samplers.TPESampler")
    found = [{"search": searches.sampler_of(s), "trials": searches.trials(s)} for s in (pso, tpe)]
    for f in found:
        f["best"] = searches.best([t for t in f["trials"] if t["score"] is not None])
    table = searches.trials_table(found)
    assert table["rows"] == [[0, 0.5, 0.2], [1, "0.900 (1 cut)", "—"], [2, "—", "—"]]
    best = searches.best_table(found)
    assert best["columns"][-1] == "default"
    assert ["`lr`", "0.002", "0.001", "0.01"] in best["rows"]  # the default lr is 0.01
    cost = searches.cost_table(found)["rows"]  # trial 0 of each (off), trial 1 of pso (on)
    assert cost == [
        ["off", 4, "1000", "1.5 (1.0–2.0)", "200"],
        ["on", 2, "100", "1.5 (1.0–2.0)", "200"],
    ]


def test_the_figure_is_drawn_from_the_table(tmp_path):
    table = {
        "columns": ["trial", {"title": "PSO"}, {"title": "TPE"}],
        "rows": [[0, 0.5, "—"], [1, "0.900 (1 cut)", 0.2], [2, 0.7, 0.3]],
    }
    searches.figure(table, tmp_path / "best.png")
    assert (tmp_path / "best.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
