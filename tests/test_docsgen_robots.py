"""docsgen.robots summarises the robots' runs by preset and curriculum setting: the median of
the seeds against the preset's bar, a verdict only on 5 seeds, a seed that never reached 90 %
counted as never, and the figure drawn with one panel per summary row."""

from __future__ import annotations

import json

import pytest
import yaml

from docsgen import robots


def make_run(root, name, preset, seed, heldout, to_90=500, minutes=10.0, curriculum=False):
    run = root / name
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text(
        yaml.safe_dump([f"+experiment={preset}", f"seed={seed}"])
    )
    env = {"robot": "iiwa", "dof": 7, "task": "tube", "objective": "arm", "obs": "pixels"}
    env |= {"target_placement": "line", "target_speed": 0.1, "target_randomize": True}
    results = {
        "config": {"seed": seed, "env": env, "agent": {}, "train": {"curriculum": curriculum}},
        "eval_history": [[100, 0.0, 1.0], [200, heldout, 1.0]],
        "episodes_to_90": to_90,
        "accuracy_last100": 0.9,
        "episodes": 200,
        "wall_seconds": 60 * minutes,
        "stopped_by": "episodes",
    }
    (run / "results.json").write_text(json.dumps(results))
    outcomes = ["win" if k % 2 else "timeout" for k in range(200)]
    (run / "episodes.csv").write_text(
        "episode,outcome\n" + "".join(f"{k},{o}\n" for k, o in enumerate(outcomes))
    )
    return run


def test_runs_group_by_preset_and_curriculum_in_the_order_they_come(tmp_path):
    runs = [
        make_run(tmp_path, "a", "iiwa_moving", 0, 0.9),
        make_run(tmp_path, "b", "iiwa_moving", 0, 0.9, curriculum=True),
        make_run(tmp_path, "c", "iiwa_moving", 1, 0.8),
    ]
    found = robots.groups(runs)
    assert list(found) == [("iiwa_moving", False), ("iiwa_moving", True)]
    assert [r.name for r in found[("iiwa_moving", False)]] == ["a", "c"]
    assert robots.row(runs[1])[0] == "`iiwa_moving` (curriculum), 0"


@pytest.mark.parametrize(
    ("heldout", "minutes", "expected"),
    [
        ([0.9, 0.9, 0.85, 0.5, 0.2], [10] * 5, "met"),  # the median is 0.85: on the bar
        ([0.9, 0.9, 0.8, 0.5, 0.2], [10] * 5, "not met"),
        ([0.9, 0.9, 0.5, 0.5], [10] * 4, "not judged: 4 of 5 seeds"),  # 0.9 or 0.5 with a 5th
        # what the missing seeds cannot change: a 4th and 5th at 1.0 leave the median at 0.68,
        # and a 4th and 5th at 0.0 leave it at 0.9
        (
            [0.12, 0.32, 0.68],
            [60] * 3,
            "not met, decided on 3 of 5 seeds: no other seeds could lift the median",
        ),
        (
            [0.9, 0.9, 0.95],
            [10] * 3,
            "met, decided on 3 of 5 seeds: no other seeds could sink the median",
        ),
        ([], [], "not judged: 0 of 5 seeds"),
    ],
)
def test_the_verdict_is_the_median_of_five_seeds_against_the_bar(heldout, minutes, expected):
    assert robots.verdict("iiwa_moving", heldout, [None] * len(heldout), minutes) == expected


def test_minutes_over_the_bound_fail_a_met_bar_and_never_counts_as_never():
    to_90 = [600, 700, None, None, 800]  # the median is 800 with the two nevers last
    assert robots.verdict("iiwa_touch", [1.0] * 5, to_90, [12] * 5) == "met"
    assert robots.verdict("iiwa_touch", [1.0] * 5, to_90, [25] * 5) == "not met: over its minutes"
    assert robots.verdict("iiwa_touch", [1.0] * 5, [600, None, None, None, 800], [12] * 5) == (
        "not met"
    )
    assert robots.verdict("iiwa_touch_oracle", [1.0], [600], [12]) == "no target"
    # four seeds over the bound: a fifth of no time cannot bring the median minutes under it
    assert robots.verdict("iiwa_touch", [1.0] * 4, [600] * 4, [25] * 4).startswith(
        "not met, decided"
    )
    assert robots.verdict("iiwa_touch", [1.0] * 3, [600] * 3, [12] * 3).startswith("met, decided")
    assert (
        robots.verdict("iiwa_touch", [1.0] * 2, [600] * 2, [12] * 2) == "not judged: 2 of 5 seeds"
    )


def test_a_summary_row_gives_median_range_and_the_seeds_that_got_there(tmp_path):
    runs = [
        make_run(tmp_path, f"s{s}", "iiwa_moving", s, h, to_90=t, minutes=m)
        for s, (h, t, m) in enumerate(
            [(0.9, 500, 10), (0.7, None, 12), (1.0, 900, 11), (0.8, 700, 13), (0.95, None, 9)]
        )
    ]
    row = dict(zip(robots.SUMMARY, robots.summary_row("iiwa_moving", False, runs), strict=True))
    assert row["seeds"] == "0, 1, 2, 3, 4"
    assert row["held-out reach at the last evaluation, median (range)"] == "0.90 (0.70–1.00)"
    assert row["episodes to last-100 ≥ 90 %, median (seeds that got there)"] == (
        "700 (500–900) (3/5)"
    )
    assert row["minutes, median (range)"] == "11.0 (9.0–13.0)"
    assert row["verdict (median of 5 seeds)"] == "met"


def test_the_figure_has_one_panel_per_summary_row(tmp_path):
    runs = [
        make_run(tmp_path, "a", "iiwa_moving", 0, 0.9),
        make_run(tmp_path, "b", "iiwa_moving", 1, 0.9),
        make_run(tmp_path, "c", "iiwa_moving", 0, 0.9, curriculum=True),
    ]
    out = tmp_path / "curves.png"
    robots.figure(runs, out)
    import matplotlib.image

    height, width = matplotlib.image.imread(out).shape[:2]
    assert (width, height) == (8 * 90, int(3.2 * 90))  # two panels side by side, one row
