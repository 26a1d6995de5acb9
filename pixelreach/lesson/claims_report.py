"""The claims command's analysis of finished runs: the table (median and range over seeds), each
claim's verdict with its numbers, claims.md / .csv / .json and the two figures.

It reads only the run dicts that claims.run_one returns, so it is tested on synthetic runs.
"""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np

from pixelreach.training.files import atomic_path, write_csv, write_json, write_text
from pixelreach.training.metrics import rolling_accuracy

CURVE_WINDOW = 20  # episodes in the plotted reach-rate curve (smoother than 1, sharper than 100)
TARGET_REACH, TARGET_EPISODES = 0.95, 300  # shaped: >= 95 % over 100 episodes within 300

COLUMNS = (
    ("reach_last100", "reach rate, last 100 (training)"),
    ("episodes_to_95", "episodes to 95 %"),
    ("final_distance_last100", "final distance m (training)"),
    ("max_tip_speed_last100", "max tip speed m/s (training)"),
    ("greedy_reached", "greedy: reached"),
    ("overshoot", "greedy: overshoot m"),
    ("greedy_max_tip_speed", "greedy: max tip speed m/s"),
    ("joint_limit_hits", "greedy: joint-limit hits / episode"),
    ("wall_seconds", "wall s per run"),
)


def median_of(runs: list[dict], key: str):
    """Median over seeds; episodes_to_95 counts a run that never got there as infinity."""
    values = [r.get(key) for r in runs]
    if key == "episodes_to_95":
        values = [float("inf") if v is None else v for v in values]
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def summarise(runs: list[dict]) -> dict[str, dict]:
    table = {}
    for mode in dict.fromkeys(r["mode"] for r in runs):
        ok = [r for r in runs if r["mode"] == mode and "error" not in r]
        row = {"runs": len(ok), "failed": sum(r["mode"] == mode and "error" in r for r in runs)}
        for key, _ in COLUMNS:
            vals = [r[key] for r in ok if r.get(key) is not None]
            row[key] = median_of(ok, key) if ok else None
            row[f"{key}_range"] = [min(vals), max(vals)] if vals else None
        table[mode] = row
    return table


def _fmt(value) -> str:
    if value is None:
        return "n/a"
    if value == float("inf"):
        return "never"
    return f"{value:.3g}" if isinstance(value, float) else str(value)


def verdicts(t: dict[str, dict]) -> list[dict]:
    """Each claim: held or not, and the numbers behind the call."""
    g = lambda mode, key: (t.get(mode) or {}).get(key)  # noqa: E731
    out = []

    def claim(name: str, held: bool | None, numbers: str, why_not: str) -> None:
        word = {True: "held", False: "did not hold", None: "not measured"}[held]
        out.append(
            {"claim": name, "verdict": word, "text": numbers + ("" if held else f" {why_not}")}
        )

    sparse, shaped = g("sparse", "reach_last100"), g("shaped", "reach_last100")
    if None not in (sparse, shaped):
        claim(
            "sparse barely trains",
            sparse <= 0.5 * shaped,
            f"sparse reaches {sparse:.0%} over the last 100 episodes against shaped's "
            f"{shaped:.0%} (median of seeds; held if at most half).",
            f"Episodes to 95 %: sparse {_fmt(g('sparse', 'episodes_to_95'))}, shaped "
            f"{_fmt(g('shaped', 'episodes_to_95'))}: with this goal tolerance the random phase "
            "already reaches often enough for the sparse signal to propagate.",
        )
    e95 = g("shaped", "episodes_to_95")
    if e95 is not None:
        claim(
            "shaped trains fast",
            e95 <= TARGET_EPISODES and shaped >= TARGET_REACH,
            f"shaped reaches 95 % of the last 100 episodes at episode {_fmt(e95)} (median), "
            f"{shaped:.0%} at the end (target: 95 % within {TARGET_EPISODES}).",
            "It learns, but slower than the target: see reach_rate.png for where it flattens.",
        )
    mo, so = g("misshaped", "overshoot"), g("shaped", "overshoot")
    ms, ss = g("misshaped", "greedy_max_tip_speed"), g("shaped", "greedy_max_tip_speed")
    if None not in (mo, so, ms, ss):
        claim(
            "mis-shaped flies at the target and overshoots",
            mo > 2 * so and ms > ss,
            f"greedy overshoot {mo:.3f} m (mis-shaped) vs {so:.3f} m (shaped), max tip speed "
            f"{ms:.2f} vs {ss:.2f} m/s (held if overshoot > 2x and faster).",
            "Rewarding approach speed paid for speed toward the goal, but the policy also learned "
            "to brake: the distance traces in distance.png show it.",
        )
    pe, pr = g("potential", "episodes_to_95"), g("potential", "greedy_reached")
    pl = g("potential", "reach_last100")
    if None not in (pe, pr, e95, pl):
        when = "never reaches 95 % of the last 100 episodes"
        if pe != float("inf"):
            when = f"reaches 95 % of the last 100 episodes at episode {_fmt(pe)}"
        claim(
            "potential-based trains fast while keeping sparse's optimum",
            pe <= max(TARGET_EPISODES, 1.5 * e95) and pr >= 0.9,
            f"potential {when} (shaped: episode {_fmt(e95)}; "
            f"potential ends at {pl:.0%}) and its greedy policy reaches the goal in {pr:.0%} of "
            f"episodes, the sparse optimum (held if within max({TARGET_EPISODES}, 1.5x shaped's) "
            "episodes and >= 90 % reached).",
            "The shaping term telescopes, so the optimum is sparse's; what failed is the speed.",
        )
    hn, he = g("shaped", "joint_limit_hits"), g("shaped+energy", "joint_limit_hits")
    if None not in (hn, he):
        claim(
            "no energy penalty slams the joints to their limits",
            hn > 0 and hn >= 2 * he,
            f"joint-limit hits per greedy episode: {hn:.1f} without the energy penalty, {he:.1f} "
            f"with it; max tip speed {_fmt(ss)} vs "
            f"{_fmt(g('shaped+energy', 'greedy_max_tip_speed'))} m/s (held if >= 2x and > 0).",
            "Without a penalty the shaped policy still stayed off its limits: the goals lie "
            "inside the workspace, so full torque is not needed to reach them.",
        )
    return out


def markdown(table: dict, claims: list[dict], meta: dict) -> str:
    head = "| mode | runs | " + " | ".join(name for _, name in COLUMNS) + " |"
    lines = [
        "# The course page's reward claims, measured with SAC (median over seeds, range)",
        "",
        f"{meta['seeds']} seeds x {meta['episodes']} episodes, {meta['jobs']} runs at a time, "
        f"{meta['total_wall_seconds']} s in all"
        f"{' (this pass, over reused runs)' if meta.get('reused') else ''}; "
        f"overrides {meta['overrides']}.",
        "",
        head,
        "|" + "---|" * (len(COLUMNS) + 2),
    ]
    for mode, row in table.items():
        cells = []
        for key, _ in COLUMNS:
            rng = row[f"{key}_range"]
            span = f" ({_fmt(rng[0])}-{_fmt(rng[1])})" if rng and rng[0] != rng[1] else ""
            cells.append(_fmt(row[key]) + span)
        lines.append(f"| {mode} | {row['runs']} | " + " | ".join(cells) + " |")
    lines += ["", "## The claims", ""]
    lines += [f"- **{c['claim']}: {c['verdict']}.** {c['text']}" for c in claims]
    return "\n".join(lines) + "\n"


def figures(runs: list[dict], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in runs if "error" not in r]
    by_mode = {m: [r for r in ok if r["mode"] == m] for m in dict.fromkeys(r["mode"] for r in ok)}
    paths = []
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for mode, rs in by_mode.items():
        n = min(len(r["wins"]) for r in rs)
        curves = np.array([rolling_accuracy(r["wins"][:n], CURVE_WINDOW) for r in rs])
        x = np.arange(1, n + 1)
        (line,) = ax.plot(x, curves.mean(0), label=f"{mode} ({len(rs)} seeds)")
        ax.fill_between(x, curves.min(0), curves.max(0), color=line.get_color(), alpha=0.15)
    ax.axhline(TARGET_REACH, color="grey", lw=0.8, ls="--")
    ax.set(xlabel="training episode", ylabel=f"reach rate, last {CURVE_WINDOW} episodes")
    ax.set(ylim=(-0.02, 1.02), title="SAC on point-reach: mean over seeds, band = min-max")
    ax.legend(loc="lower right", fontsize=8)
    paths.append(_save(fig, out / "reach_rate.png"))

    fig, axes = plt.subplots(1, len(by_mode), figsize=(3.2 * len(by_mode), 3.2), sharey=True)
    for ax, (mode, rs) in zip(np.atleast_1d(axes), by_mode.items(), strict=False):
        typical = sorted(rs, key=lambda r: r["reach_last100"])[len(rs) // 2]  # the median seed
        for d in typical["distance_traces"][:3]:
            ax.plot(np.arange(len(d)) * 0.1, d, lw=1)
        ax.axhline(typical["goal_tolerance"], color="grey", lw=0.8, ls="--")
        ax.set(title=f"{mode}\n(seed {typical['seed']})", xlabel="time s")
    np.atleast_1d(axes)[0].set_ylabel("tip to goal m (dashed: tolerance)")
    fig.suptitle("greedy episodes, reach does not end them", fontsize=9)
    paths.append(_save(fig, out / "distance.png"))
    return paths


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return path


def report(runs: list[dict], meta: dict, out: Path) -> dict:
    """Write the table, the verdicts and the figures of finished runs into ``out``."""
    table = summarise(runs)
    claims = verdicts(table)
    out.mkdir(parents=True, exist_ok=True)
    rows = [
        {"mode": m, **{k: v for k, v in row.items() if k != "runs"}} for m, row in table.items()
    ]
    write_csv(rows, out / "claims.csv")
    write_text(markdown(table, claims, meta), out / "claims.md")
    slim = [{k: v for k, v in r.items() if k not in ("wins", "distance_traces")} for r in runs]
    write_json({**meta, "table": table, "claims": claims, "runs": slim}, out / "claims.json")
    figures(runs, out)
    return {"table": table, "claims": claims}
