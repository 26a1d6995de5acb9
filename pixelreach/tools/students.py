"""The other ports' published settings (+student=...), run by ``pixelreach-reproduce
--students``: their reported figures, the same measure over pixelreach's seeds, and the table
of both."""

from __future__ import annotations

from pathlib import Path

from pixelreach.tools.reproduce_runs import SOURCE, Run, cumulative, spread
from pixelreach.tools.table_data import render_rows, rows_table, write
from pixelreach.training.files import write_text

# Other ports of the project that met its rubric (conf/student): preset -> (their reported
# result, its episode count or None where the text gives none, what they measured).
STUDENTS = {
    "s2h_arm": (0.980, 100, "cumulative accuracy, objective 1"),
    "lwohlhart_arm": (0.9206, None, "cumulative accuracy, task 1"),
    "lwohlhart_gripper": (0.8297, None, "cumulative accuracy, task 2"),
    "s2h_gripper": (0.8202, 228, "cumulative accuracy, objective 2"),
    "croomjm_arm": (0.944, 785, "cumulative accuracy, link2 or gripper base (run 2)"),
    "mitsunami_gripper": (84 / 102, 102, "cumulative accuracy, objective 2"),
    "kjames88_gripper": (0.88, 100, "cumulative accuracy, task 2"),
    "luisfelipewb_arm": (0.99, 100, "cumulative accuracy (over 99 %), objective 1"),
}
# Run by --students. s2h_gripper's batch 256 through an LSTM of 256 costs ~30x the report's
# update, hours a seed on this project's 2-core machines: its stage (STUDENTS_SLOW) runs only
# when named, --stage students_slow.
STUDENTS_RUN = (
    "s2h_arm",
    "lwohlhart_arm",
    "lwohlhart_gripper",
    "croomjm_arm",
    "mitsunami_gripper",
    "kjames88_gripper",
    "luisfelipewb_arm",
)
STUDENTS_SLOW = ("s2h_gripper",)
TITLE = "Other ports' settings"
ALONE = (
    "pixelreach-reproduce --stage students --out outputs/students, then "
    "python -m docsgen.reproduction --students outputs/students"
)


def students(runs: list[Run]) -> list[dict]:
    """Each student preset: the reported figure beside its seeds', at the same episode, as the
    median, least and most over the seeds that ran (their count in ``seeds``)."""
    measured: dict[str, list[Run]] = {}
    for run in runs:
        measured.setdefault(run.overrides["student"], []).append(run)
    rows = []
    for name, (value, episodes, what) in STUDENTS.items():
        row = {"preset": name, "reported": value, "episodes": episodes, "what": what}
        seeds = measured.get(name, [])
        if seeds:
            n = episodes or min(len(r.wins) for r in seeds)
            row["pixelreach"] = spread([cumulative(r, n) for r in seeds])
            row["pixelreach_episodes"] = n
            row["accuracy_last100"] = spread([r.results["accuracy_last100"] for r in seeds])
            row["seeds"] = sorted(int(r.overrides.get("seed", 0)) for r in seeds)
        rows.append(row)
    return rows


def students_table(ports: list[dict], alone: bool = False) -> dict:
    rows = []
    for r in ports:
        at = f" at episode {r['episodes']}" if r["episodes"] else " (episodes not stated)"
        ours, last, seeds = "not run", "", ""
        if "seeds" in r:
            ours = f"{_spread(r['pixelreach'])} at episode {r['pixelreach_episodes']}"
            last, seeds = _spread(r["accuracy_last100"]), ", ".join(map(str, r["seeds"]))
        rows.append([r["preset"], f"{r['reported']:.1%}{at}, {r['what']}", ours, last, seeds])
    return rows_table(
        [
            "preset",
            "they report",
            "pixelreach, median (range) over its seeds (same measure)",
            "last-100 at the end",
            "seeds",
        ],
        rows,
        source=ALONE if alone else SOURCE.format(flags=" --students") + ": students",
    )


def _spread(stat: dict | None) -> str:
    """Median (least–most) as percentages; one seed, or all alike, the one figure."""
    if stat is None:
        return "—"
    low, mid, high = (f"{stat[k]:.1%}" for k in ("min", "median", "max"))
    return mid if low == high else f"{mid} ({low}–{high})"


def write_students(ports: list[dict], out: Path, when: str, machine: str) -> Path:
    """The students' table alone (an --out that ran no other stage): its data and a page."""
    table = students_table(ports, alone=True)
    write({**table, "when": when, "machine": machine}, out / "data" / "reproduction-students.json")
    text = f"# {TITLE}\n\n{render_rows(table)}\n"
    return write_text(text, out / "reproduction.md")
