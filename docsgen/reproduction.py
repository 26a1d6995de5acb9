"""docs/reproduction.md, published from a pixelreach-reproduce run:

    pixelreach-reproduce --out outputs/reproduce          # the runs, figures and tables' data
    python -m docsgen.reproduction outputs/reproduce      # into docs/ (make reproduce: both)
    pixelreach-reproduce --stage students --out outputs/students      # the other ports alone
    python -m docsgen.reproduction --students outputs/students        # their table alone

Copies the run's figures into docs/ and its tables' data into docs/data/, writes the page
around them and re-renders every page's tables (tables.py). ``--check`` writes nothing and
fails when docs/reproduction.md is not what this module writes from the committed data.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from docsgen import tables

PAGE = tables.ROOT / "docs" / "reproduction.md"
TABLES = ("reproduction-headline", "reproduction-table3", "reproduction-students")
# The figures pixelreach.tools.reproduce_report draws, by file name.
PICTURES = ("reproduction_accuracy.png", "reproduction_phases.png", "reproduction_table3.png")


def _marked(name: str) -> list[str]:
    """An empty table block: tables.rendered fills it from docs/data/<name>.json."""
    return [f"<!-- table:{name} -->", f"<!-- /table:{name} -->"]


def page() -> str:
    """The page with its tables rendered from the committed data."""
    accuracy, phases, table3 = PICTURES
    lines = [
        "# The report reproduced",
        "",
        "Made by `make reproduce` (`pixelreach-reproduce`, then `python -m docsgen.reproduction "
        "outputs/reproduce`): every figure is the mean ± standard deviation over seeds 0–4 of "
        "this machine's runs; the report's numbers are quoted from its text. A second run gives "
        "the same numbers (seeded, CPU). Its tables are rendered from "
        "docs/data/reproduction-*.json, which pixelreach-reproduce writes into its --out.",
        "",
        "## The report's results",
        "",
        *_marked("reproduction-headline"),
        "",
        f"![accuracy]({accuracy})",
        "",
        f"![phases]({phases})",
        "",
        "## Table 3, under both readings",
        "",
        *_marked("reproduction-table3"),
        "",
        f"![table 3]({table3})",
        "",
        *student_lines(),
    ]
    return tables.rendered("\n".join(lines))


def student_lines() -> list[str]:
    lines = [
        "## Other ports' settings",
        "",
        "Presets of the published settings of other ports that met the project's rubric "
        "(`python train.py +student=<name>`), each on the project template's agent (its quirks "
        "on) and its port's reward: `reward=linear`, the template's, for S2H-Mobile and "
        "lwohlhart, who tuned it; a reward mode of its own for each of the other four. Measured "
        "with `pixelreach-reproduce --students` (seeds 0–4); the table names the seeds each ran.",
        "",
        *_marked("reproduction-students"),
    ]
    return lines + ["", *APART, "", *NOT_RUN, "", *CHANGED, "", *PORT_REWARDS, ""]


# Where a port's preset falls far from what the port reported (seeds 0-4, 2026-12-25), and what
# a reading of the port's plugin against the preset found.
APART = [
    "`luisfelipewb_arm` splits by seed, and why is not known. Seeds 1 and 3 win from their "
    "first or second episode (99 and 100 of 100, the port's 99 %); seeds 0, 2 and 4 win none, "
    "every episode a timeout. The port's agent is the template's, whose head stays out of the "
    "optimizer (`lazy_head`, on here as there); with the head trained instead "
    "(`agent.lazy_head=false`, a probe, not the port's setting) seed 0 still won none, seed 2 "
    "won 18 of 100 and seed 4 won 7, so the frozen head explains the split at most in part. The "
    "port reported one run. Its reward keeps the low-passed approach in single precision, as "
    "the port's C++ `float` did: a stalled arm stops earning +1 a step after 34 steps, where "
    "double precision paid it to the episode's end. That changed no seed's outcomes (the "
    "table's runs are after the change; before it, on 2026-12-25 at commit 4f23e11, seeds 0–4 "
    "had the same wins and timeouts).",
    "",
    "`mitsunami_gripper` falls far from its port's figure, and why is not known. It loses "
    "mostly by touching the tube with a link other than the gripper's base or middle (99–101 "
    "of 102 episodes on seeds 0, 1 and 3, 16–98 steps in, the gripper's box still 0.12–0.23 m "
    "from the tube), or on the ground (seeds 2 and 4). Every setting of the port's plugin was "
    "checked against the preset and agrees: the reward's terms and thresholds, the low pass, "
    "the ground's height, the links that win, a wrong link ending the episode, the agent's "
    "settings. What differs is what the port kept of the template, as every port did: 6 "
    "actions of which 2 did nothing (4 here), a timeout after 101 actions (100 here), each "
    "joint set to its new position and the physics then run with the joints passive (here "
    "the joints sweep there, stopped by the first contact), and a tube spawned half below the "
    "ground ([the original](original.md)). Which of these, if any, gave the port its 82 % on "
    "its one run is not known.",
]
NOT_RUN = [
    "`s2h_gripper` runs only where its stage is named, `pixelreach-reproduce --stage "
    "students_slow` (seeds 0-4), never under `--students`: a batch of 256 through an LSTM of 256 "
    "costs ~30x the report's update, hours a seed on a 2-core machine. It has not been run yet. "
    "Nor has `croomjm_arm`: its 785 episodes go through an LSTM, which makes about an eighth of "
    "the agent steps a second of a run without one "
    "([what a search's trial costs](results-search.md#what-a-trial-costs)).",
]
# Where this table's seed 0 differs from the one it replaced (seed 0 alone, first committed at
# 5f0e3f0 on 2026-12-14, its machine not recorded).
CHANGED = [
    "Seed 0 does not repeat the figures the first version of this table gave for it (then seed "
    "0 alone, committed at 5f0e3f0 on 2026-12-14 from a machine it did not record): s2h_arm "
    "had 100.0 % at episode 100 (97.0 % here) and lwohlhart_gripper 66.0 % at episode 200 "
    "and 88.0 % last-100 (75.5 % and 84.0 % here); lwohlhart_arm's 99.0 % is the same. The "
    "code changed in between (269 commits), and which change, or which machine, moved them "
    "is not known.",
]
# The four ports whose rewards are modes of their own (pixelreach/env/reward_<port>.py).
PORT_REWARDS = [
    "Four ports' rewards are reward modes of their own, each in one file "
    "(`pixelreach/env/reward_<port>.py`), set by their presets:",
    "",
    "- `+student=croomjm_arm` (`reward=croomjm`): a reward per touched link, +50 for the gripper "
    "base and +5 for link2, both ending the episode as the arm's wins (other links' touches go "
    "on), -10 on the ground, -1 at the timeout, the low-passed approach (α 0.3) in between; the "
    "tube drawn along x each episode. Its accuracy is the share of episodes won with either "
    "link, the port's arm figure; the port's gripper-base figure is not measured apart.",
    "- `+student=mitsunami_gripper` (`reward=mitsunami`): 100·WIN for a touch of the "
    "gripper's base or middle, LOSS/5 for another link's, 10·LOSS + 500·dx on the ground and "
    "10·LOSS at the timeout (dx: the gripper box's lowest x less the tube box's), and "
    "WIN(1 − tanh d) − 100·dx while the low-passed approach exceeds 0.01 m a step, "
    "LOSS − 10 d otherwise (WIN 100, LOSS −100).",
    "- `+student=kjames88_gripper` (`reward=kjames88`): ±100, −50 for a wrong contact of the "
    "gripper's middle and −25 for another link's, and (2.5 − d²)/2.5, less 1 when the "
    "distance grew and 1 for the step, in between; steps of 0.05 rad, episodes of 200 steps.",
    "- `+student=luisfelipewb_arm` (`reward=luisfelipewb`): +100 on a win, −50 on a loss, "
    "−10 at the timeout, +1 or −2 on the sign of the low-passed approach (α 0.05).",
    "",
    "They read the arm links touching the tube and the two boxes' x, which the env hands every "
    "reward mode in its `Step` record; `tests/env/test_reward_ports.py` checks each against "
    "the port's formula on steps worked out by hand.",
]


def publish(out: Path, students_only: bool = False) -> None:
    """The run in ``out`` into docs/: figures, tables' data, the page, every table re-rendered;
    with ``students_only``, the students' table alone (``--stage students`` into an out of its
    own), the others kept as they are."""
    if students_only:
        data = out / "data" / "reproduction-students.json"
        if not data.is_file():
            raise FileNotFoundError(f"not a finished students stage: no {data}")
        shutil.copyfile(data, tables.DATA / data.name)
        PAGE.write_text(page())
        tables.refresh()
        return
    wanted = [*(out / n for n in PICTURES), *(out / "data" / f"{t}.json" for t in TABLES)]
    missing = [p for p in wanted if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"not a finished pixelreach-reproduce run: no {missing[0]}")
    for name in PICTURES:
        shutil.copyfile(out / name, PAGE.parent / name)
    for name in TABLES:
        shutil.copyfile(out / "data" / f"{name}.json", tables.DATA / f"{name}.json")
    PAGE.write_text(page())
    tables.refresh()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m docsgen.reproduction")
    parser.add_argument("out", type=Path, nargs="?", help="pixelreach-reproduce's --out")
    parser.add_argument("--check", action="store_true", help="fail if the page is stale")
    parser.add_argument("--students", action="store_true", help="publish the students' table alone")
    args = parser.parse_args(argv)
    if args.check:
        if PAGE.read_text() != page():
            print(f"{PAGE.name} is stale: python -m docsgen.reproduction <out>", file=sys.stderr)
            return 1
        return 0
    if args.out is None:
        parser.error("the run's directory (pixelreach-reproduce's --out) is needed")
    try:
        publish(args.out, students_only=args.students)
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"published {args.out} into {PAGE} and {tables.DATA}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
