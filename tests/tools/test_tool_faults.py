"""The tools held to train's rule (issue 40, class D): a bad argument is one line naming it, exit
2, before any job starts and with nothing written; a damaged job of a sweep is one line naming
the path and the fault, and the study summarises the rest. In-process and cheap: no training."""

from __future__ import annotations

import argparse
import csv
import json

import pytest

from pixelreach.tools import args as a
from pixelreach.tools import bench, reproduce, study
from pixelreach.tools.jobs import read_job


def refused(capsys, call, *argv) -> str:
    """The one line a refusal printed, after exit 2."""
    with pytest.raises(SystemExit) as exit_:
        call(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_.value.code == 2 and len(err) == 1, err
    return err[0]


@pytest.fixture
def no_jobs(monkeypatch):
    """Any training run or subprocess a tool would launch fails the test."""
    import subprocess

    def launched(*args, **kwargs):
        raise AssertionError(f"a job was launched: {args}")

    monkeypatch.setattr(subprocess, "run", launched)
    monkeypatch.setattr(subprocess, "Popen", launched)


def test_bench_learn_refuses_a_negative_seed_before_any_job(tmp_path, capsys, no_jobs):
    out = tmp_path / "learn.json"
    line = refused(capsys, bench.main, "learn", "--seeds=-3", "--out", str(out))
    assert line.startswith("error: --seeds=-3 must be >= 0"), line
    assert not list(tmp_path.iterdir())


def test_bench_sac_refuses_zero_episodes_in_one_line(tmp_path, capsys, no_jobs):
    line = refused(capsys, bench.main, "sac", "--episodes=0", "--out", str(tmp_path / "s.json"))
    assert line.startswith("error: --episodes=0 must be >= 1"), line
    assert not list(tmp_path.iterdir())


def subcommands() -> dict[str, argparse.ArgumentParser]:
    (sub,) = [x for x in bench.build_parser()._actions if isinstance(x, argparse._SubParsersAction)]
    return dict(sub.choices)


@pytest.mark.parametrize("command", list(subcommands()))
def test_every_bench_subcommand_refuses_a_count_below_its_bound(command, tmp_path, capsys, no_jobs):
    counts = [x for x in subcommands()[command]._actions if isinstance(x.type, a.Whole)]
    assert counts, f"{command} has no bounded count"
    for action in counts:
        flag = action.option_strings[-1]
        for value in {action.type.low - 1, -1}:  # zero where it must be >= 1, and a negative
            out = tmp_path / "out.json"
            line = refused(capsys, bench.main, command, f"{flag}={value}", "--out", str(out))
            assert line.startswith(f"error: {flag}={value} must be >= {action.type.low}"), line
            assert not list(tmp_path.iterdir())


def tool_parsers():
    yield "study", study.build_parser()
    yield "reproduce", reproduce.build_parser()
    yield "bench", bench.build_parser()
    for name, parser in subcommands().items():
        yield f"bench {name}", parser


@pytest.mark.parametrize(("name", "parser"), [pytest.param(*p, id=p[0]) for p in tool_parsers()])
def test_every_tool_argument_goes_through_the_shared_checks(name, parser):
    """The root of the bench faults: a bare int (or float) takes any number, and argparse's
    refusal is a usage block. Every parser is a.Parser, every number a.Whole or a.Positive."""
    assert isinstance(parser, a.Parser), name
    bare = [x.dest for x in parser._actions if x.type in (int, float)]
    assert not bare, f"{name}: {bare} unbounded"


def test_reproduce_with_an_unknown_stage_is_one_line_and_writes_nothing(tmp_path, capsys, no_jobs):
    out = tmp_path / "r"
    line = refused(capsys, reproduce.main, "--out", str(out), "--stage", "bogus")
    assert "--stage" in line and "bogus" in line
    # a stage named as an override: refused by the check, before a stage starts or a log opens
    line = refused(capsys, reproduce.main, "--out", str(out), "--stage", "lr_study", "bogus")
    assert line.startswith("error: stage lr_study: bad overrides") and "'bogus'" in line, line
    assert not out.exists()
    line = refused(capsys, reproduce.main, "--out", str(out), "--reuse")
    assert line.startswith(f"error: --reuse: {out} holds no objective1") and not out.exists()


def sweep_of_three(root):
    """Three finished jobs, lr 0.01/0.02/0.03, and the grid's multirun.yaml, by hand."""
    for k in range(3):
        job = root / str(k)
        (job / ".hydra").mkdir(parents=True)
        (job / ".hydra" / "overrides.yaml").write_text(f"- lr=0.0{k + 1}\n- seed=0\n")
        (job / "results.json").write_text(json.dumps({"accuracy_last100": 0.5}))
    task = "task: ['lr=0.01,0.02,0.03', 'seed=0']"
    (root / "multirun.yaml").write_text(f"hydra:\n  overrides:\n    {task}\n")
    return root


DAMAGES = {  # name: (file, its content, the fault the line names)
    "truncated results.json": ("1/results.json", '{"accuracy_last1', "not JSON"),
    "non-object results.json": ("1/results.json", "[1, 2]", "not an object"),
    "broken overrides.yaml": ("1/.hydra/overrides.yaml", "- lr=0.02\n  - : [\n", "not YAML"),
    "broken multirun.yaml": ("multirun.yaml", "hydra: {overrides: [\n", "not YAML"),
    "broken config.yaml": ("1/.hydra/config.yaml", "agent: {gamma: [\n", "not YAML"),
    "eval_clean.json of another kind": ("1/eval_clean.json", '{"rate": 1}', "no reach_rate"),
    "truncated episodes.csv": ("1/episodes.csv", "episode,outcome\n1,win\n2", "truncated"),
    "episodes.csv cut in a row": ("1/episodes.csv", "episode,outcome\n1\n", "truncated (row 1"),
}


@pytest.mark.parametrize("damage", list(DAMAGES))
def test_the_study_names_a_damaged_file_and_summarises_the_rest(damage, tmp_path, capsys):
    sweep = sweep_of_three(tmp_path / "sweep")
    name, content, fault = DAMAGES[damage]
    (sweep / name).write_text(content)
    if name.startswith("1/"):  # the one place that reads a job: it is damaged, not a traceback
        job = read_job(sweep / "1")
        assert job.status == "damaged" and job.error.startswith(f"{sweep / name}: {fault}")
    assert study.main([str(sweep)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{sweep / name}: {fault}" in err[0], err
    with open(sweep / "study.csv") as f:
        lrs = [r["lr"] for r in csv.DictReader(f)]
    assert lrs == (["0.01", "0.02", "0.03"] if name == "multirun.yaml" else ["0.01", "0.03"])
    assert str(sweep / name) in (sweep / "study.md").read_text()


def test_every_damaged_job_is_named_not_only_the_first(tmp_path, capsys):
    sweep = sweep_of_three(tmp_path / "sweep")
    (sweep / "0" / "results.json").write_text("{")
    (sweep / "2" / "results.json").write_text('"a string"')
    assert study.main([str(sweep)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "0/results.json" in err[0] and "2/results.json" in err[1], err


def test_an_episodes_csv_short_of_the_runs_episodes_is_damaged(tmp_path):
    sweep = sweep_of_three(tmp_path / "sweep")
    (sweep / "1" / "results.json").write_text(json.dumps({"accuracy_last100": 0.5, "episodes": 3}))
    (sweep / "1" / "episodes.csv").write_text("episode,outcome\n1,win\n2,win\n")
    job = read_job(sweep / "1")
    assert job.status == "damaged", job
    assert (
        job.error
        == f"{sweep}/1/episodes.csv: truncated (2 rows where results.json counts 3 episodes)"
    )
    (sweep / "1" / "episodes.csv").write_text("episode,outcome\n1,win\n2,win\n3,timeout\n")
    assert read_job(sweep / "1").status == "finished"
