"""pixelreach-reproduce: its arithmetic on runs made by hand, and (slow) the whole pipeline."""

import json
import subprocess
import sys

import numpy as np
import pytest

from docsgen import reproduction, tables
from pixelreach.tools.reproduce import TABLE3, headline, table3
from pixelreach.tools.reproduce_report import write_report
from pixelreach.tools.reproduce_runs import Run, cumulative
from pixelreach.tools.students import STUDENTS, students, students_table
from pixelreach.tools.table_data import render_rows


def run(wins, lr=None, accuracy=None) -> Run:
    wins = np.array(wins, bool)
    results = {"accuracy_last100": float(wins[-100:].mean()) if accuracy is None else accuracy}
    return Run({"lr": lr} if lr else {}, results, wins, np.linspace(0.9, 0.05, len(wins)))


def test_headline_reads_the_reports_checkpoints():
    obj1 = [run([False] * 10 + [True] * 190) for _ in range(2)]  # 90 % at 100, 100 % at 200
    obj2 = [run([False] * 100 + [True] * 200), run([False] * 50 + [True] * 250)]
    rows = {what: ours for what, _, ours in headline(obj1, obj2)}
    assert rows["objective 1 over 95 % after ~100 runs: last-100 at episode 100"] == "90.0% ± 0.0%"
    assert rows["objective 1: episodes to 95 % (last 100)"] == "105 ± 0 (n=2)"
    # cumulative success after 230 runs: 130/230 and 180/230
    assert cumulative(obj2[0], 230) == pytest.approx(130 / 230)
    m = (130 / 230 + 180 / 230) / 2
    assert rows["objective 2: overall (cumulative) success after 230 runs"].startswith(f"{m:.1%}")


def test_table3_groups_by_lr_and_reads_the_column_both_ways():
    fixed = [run([True], lr="0.1", accuracy=a) for a in (0.2, 0.4)]
    fixed += [run([True], lr=lr, accuracy=0.5) for lr in ("0.01", "0.001")]
    rows = table3(fixed, fixed)
    by_lr = {r["lr"]: r for r in rows}
    assert by_lr["0.1"]["fixed"] == pytest.approx(0.3) and by_lr["0.1"]["fixed_runs"] == 2
    assert by_lr["0.1"]["fixed_std"] == pytest.approx(0.1)
    for lr, (value, _) in TABLE3.items():
        assert by_lr[lr]["report_as_failure"] == pytest.approx(1 - value)


def test_students_are_measured_at_their_reported_episode_and_unrun_ones_say_so():
    def seed(n, early_losses, last):
        wins = np.array([0] * early_losses + [1] * (200 - early_losses))
        return Run({"student": "s2h_arm", "seed": str(n)}, {"accuracy_last100": last}, wins, [])

    seeds = [seed(2, 20, 0.9), seed(0, 40, 1.0), seed(1, 30, 0.8)]  # 80, 60, 70 % in 100
    rows = {r["preset"]: r for r in students(seeds)}
    assert set(rows) == set(STUDENTS)
    assert rows["s2h_arm"]["pixelreach"] == pytest.approx({"median": 0.7, "min": 0.6, "max": 0.8})
    assert rows["s2h_arm"]["pixelreach_episodes"] == 100
    assert rows["s2h_arm"]["seeds"] == [0, 1, 2]
    assert "pixelreach" not in rows["s2h_gripper"]
    table = render_rows(students_table(list(rows.values())))
    assert "| 70.0% (60.0%–80.0%) at episode 100 | 90.0% (80.0%–100.0%) | 0, 1, 2 |" in table
    assert table.count("| not run |") == len(STUDENTS) - 1  # all but s2h_arm


def test_a_students_stage_alone_writes_and_publishes_its_table_alone(tmp_path, monkeypatch):
    from pixelreach.tools.students import write_students

    one = Run({"student": "kjames88_gripper", "seed": "0"}, {"accuracy_last100": 0.5},
              np.array([1, 0] * 50), [])  # fmt: skip
    write_students(students([one]), tmp_path / "out", "2026-12-25", "a CPU")
    assert [p.name for p in (tmp_path / "out" / "data").iterdir()] == ["reproduction-students.json"]
    docs = tmp_path / "docs"
    (docs / "data").mkdir(parents=True)
    for name in ("reproduction-headline", "reproduction-table3"):  # kept as they are
        (docs / "data" / f"{name}.json").write_text(json.dumps(
            {"columns": ["a"], "rows": [[name]]}
        ))  # fmt: skip
    monkeypatch.setattr(tables, "DATA", docs / "data")
    monkeypatch.setattr(tables, "pages", lambda: [docs / "reproduction.md"])
    monkeypatch.setattr(reproduction, "PAGE", docs / "reproduction.md")
    assert reproduction.main(["--students", str(tmp_path / "no-run")]) == 2
    assert reproduction.main(["--students", str(tmp_path / "out")]) == 0
    page = (docs / "reproduction.md").read_text()
    assert "| 50.0% at episode 100 | 50.0% | 0 |" in page and "| reproduction-table3 |" in page


HEAD = [("objective 1 eventually over 95 % (last 100)", "> 95 %", "99.8% ± 0.4%")]
ROWS = [
    {
        "lr": lr,
        "report": v,
        "report_as_failure": 1 - v,
        "report_std": s,
        "fixed": 0.5,
        "fixed_std": 0.1,
        "original": 0.4,
        "original_std": 0.2,
    }  # fmt: skip
    for lr, (v, s) in TABLE3.items()
]
TABLE3_LINE = "| 0.01 | 0.198 | 0.802 | 0.185 | 0.500 ± 0.100 | 0.400 ± 0.200 |"


def finished_run(out):
    """What pixelreach-reproduce leaves in ``out``: its report, tables' data and figures."""
    pictures = [out / name for name in reproduction.PICTURES]
    for path in pictures:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(b"a png")
    return write_report(HEAD, ROWS, students([]), pictures, out, "2026-12-24", "a CPU")


def test_the_run_writes_each_tables_data_and_a_report_that_shows_them(tmp_path):
    md = finished_run(tmp_path)
    written = {p.stem: json.loads(p.read_text()) for p in (tmp_path / "data").glob("*.json")}
    assert set(written) == set(reproduction.TABLES)
    assert written["reproduction-table3"]["machine"] == "a CPU"
    text = md.read_text()
    assert TABLE3_LINE in text and text.count("| not run |") == len(STUDENTS)
    assert all(f"({name})" in text for name in reproduction.PICTURES)


def test_the_committed_page_is_what_the_generator_writes_from_the_committed_data():
    assert reproduction.main(["--check"]) == 0
    assert reproduction.PAGE.read_text() == reproduction.page()


def test_a_run_is_published_into_docs_and_its_tables_rendered(tmp_path, monkeypatch):
    docs = tmp_path / "docs"
    monkeypatch.setattr(tables, "DATA", docs / "data")
    monkeypatch.setattr(tables, "pages", lambda: [docs / "reproduction.md"])
    monkeypatch.setattr(reproduction, "PAGE", docs / "reproduction.md")
    (docs / "data").mkdir(parents=True)
    assert reproduction.main([str(tmp_path / "no-run")]) == 2  # nothing half-published
    assert list((docs / "data").iterdir()) == []
    finished_run(tmp_path / "out")
    assert reproduction.main([str(tmp_path / "out")]) == 0
    assert TABLE3_LINE in (docs / "reproduction.md").read_text()
    assert (docs / reproduction.PICTURES[0]).read_bytes() == b"a png"
    assert reproduction.main(["--check"]) == 0


@pytest.mark.slow
def test_the_pipeline_writes_the_page(tmp_path):
    out = tmp_path / "reproduce"
    cmd = [sys.executable, "-m", "pixelreach", "reproduce", "--out", str(out),
           "train.episodes=3", "env.max_steps=8", "agent.replay_size=500"]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    page = (out / "reproduction.md").read_text()
    assert "Table 3" in page and (out / "reproduction_phases.png").stat().st_size > 1000
    data = json.loads((out / "reproduction.json").read_text())
    assert len(data["table3"]) == 3 and all(r["fixed_runs"] == 5 for r in data["table3"])
    assert reproduction.publish  # the run is what docsgen.reproduction takes
    assert sorted(p.stem for p in (out / "data").glob("*.json")) == sorted(reproduction.TABLES)


@pytest.mark.parametrize(
    "argv",
    [["--stage", "lr_study"], ["--stage", "students", "--stage", "objective1"], ["--reuse"]],
)
def test_a_run_that_would_leave_the_report_short_is_refused_before_it_starts(
    tmp_path, capsys, argv
):
    from pixelreach.tools.reproduce import main

    out = tmp_path / "out"
    with pytest.raises(SystemExit) as stop:
        main(["--out", str(out), *argv])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    said = "holds no" if argv == ["--reuse"] else "would hold no"
    assert len(err) == 1 and said in err[0] and "lr_original" in err[0], err
    assert not out.exists()  # nothing written


def _job(sweep, name: str, student: str, seed: int, wins: list[int]) -> None:
    """A finished job of a students' stage: its overrides, episodes and results."""
    job = sweep / name
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(f"- +student={student}\n- seed={seed}\n")
    rows = "".join(f"{'win' if w else 'timeout'},0.1\n" for w in wins)
    (job / "episodes.csv").write_text("outcome,exploration\n" + rows)
    (job / "results.json").write_text(json.dumps({"accuracy_last100": sum(wins) / len(wins)}))


def test_the_slow_students_stage_runs_only_when_named_and_joins_the_students_table(tmp_path):
    from pixelreach.tools import reproduce

    def stages(*argv: str) -> list[str]:
        return reproduce.chosen_stages(reproduce.build_parser().parse_args(list(argv)))

    assert stages() == reproduce.REPORT_STAGES and "students_slow" not in stages("--students")
    assert stages("--stage", "students_slow") == ["students_slow"]
    out = tmp_path / "out"
    assert reproduce.missing_stages(out, ["students_slow"]) == []  # its table alone
    assert reproduce.missing_stages(out, ["students_slow", "objective1"]) != []
    _job(out / "students_slow", "0", "s2h_gripper", 0, [1, 0] * 114)
    assert reproduce.students_only(out)
    _job(out / "students", "0", "s2h_arm", 3, [1] * 100)
    rows = {r["preset"]: r for r in students(reproduce.student_runs(out))}
    assert rows["s2h_gripper"]["seeds"] == [0] and rows["s2h_arm"]["seeds"] == [3]
    assert rows["s2h_gripper"]["pixelreach"]["median"] == pytest.approx(0.5)  # at episode 228
    (out / "objective1").mkdir()
    assert not reproduce.students_only(out)
