"""docs/reproduction.md, published from a pixelreach-reproduce run:

    pixelreach-reproduce --out outputs/reproduce          # the runs, figures and tables' data
    python -m docsgen.reproduction outputs/reproduce      # into docs/ (make reproduce: both)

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
        "on) and reward (`reward=linear`). Measured with `pixelreach-reproduce --students`, "
        "seed 0 only: one run each.",
        "",
        *_marked("reproduction-students"),
    ]
    return lines + ["", *NOT_EXPRESSED, ""]


# The ports whose published settings pixelreach's parameters cannot express, and why.
NOT_EXPRESSED = [
    "`s2h_gripper` ships as a preset but is not run here: a batch of 256 through an LSTM of 256 "
    "costs ~30x the report's update, hours on a 2-core machine.",
    "",
    "Not expressible, so no preset: croomjm's (a reward per touched link, +50 for the gripper "
    "base and +5 for link2, and a timeout of -1 unlike the ground's -10), mitsunami's (an "
    "interim reward of WIN(1 - tanh d) minus an x-offset term, and a ground penalty from the "
    "gripper's and the tube's x), kjames88's (an interim reward quadratic in the distance, "
    "minus a step cost and a penalty when the distance grew, and wrong-contact penalties per "
    "link) and luisfelipewb's (+1/-2 on the sign of the low-passed approach, and a timeout "
    "penalty apart from the loss). Each would need a reward mode of its own; `reward=linear` "
    "covers the template's reward, which S2H-Mobile and lwohlhart tuned.",
]


def publish(out: Path) -> None:
    """The run in ``out`` into docs/: figures, tables' data, the page, every table re-rendered."""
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
    args = parser.parse_args(argv)
    if args.check:
        if PAGE.read_text() != page():
            print(f"{PAGE.name} is stale: python -m docsgen.reproduction <out>", file=sys.stderr)
            return 1
        return 0
    if args.out is None:
        parser.error("the run's directory (pixelreach-reproduce's --out) is needed")
    try:
        publish(args.out)
    except FileNotFoundError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"published {args.out} into {PAGE} and {tables.DATA}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
