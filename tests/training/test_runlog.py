"""One run directory is one TensorBoard run: the curves against the episode and against the
agent step share its event file, and a resume drops what a killed run wrote past its
checkpoint on each curve's own axis."""

from __future__ import annotations

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from pixelreach.training.runlog import BY_STEP, RunLog

STEPS = {1: 20, 2: 40, 3: 60, 4: 80, 5: 100}  # episode -> the agent step it ended at


def write(log: RunLog, episodes) -> None:
    summary = {"accuracy_last100": 0.5, "accuracy_cumulative": 0.5, "accuracy_ma50": 0.5}
    for n in episodes:
        log.episode(n, summary, {"win": 1}, {"return": float(n)}, STEPS[n])
        log.evaluation(n, {"reach_rate": 0.5}, STEPS[n])
    log.writer.flush()


def curves(run_dir) -> EventAccumulator:
    return EventAccumulator(str(run_dir), size_guidance={"scalars": 0}).Reload()


def test_both_axes_are_one_run_and_a_resume_keeps_each_point_once(tmp_path):
    log = RunLog(tmp_path)
    write(log, range(1, 6))  # killed after episode 5, its last checkpoint at episode 3
    log.close()
    assert [p.name for p in tmp_path.iterdir() if p.is_dir()] == []
    resumed = RunLog(tmp_path, resumed_at=(3, STEPS[3]))
    write(resumed, (4, 5))
    resumed.close()
    events = curves(tmp_path)
    for tag in ("accuracy/last100", "episode/return", "eval/reach_rate"):
        assert [e.step for e in events.Scalars(tag)] == [1, 2, 3, 4, 5], tag
        assert [e.step for e in events.Scalars(BY_STEP + tag)] == list(STEPS.values()), tag
    assert [e.value for e in events.Scalars("episode/return")] == [1, 2, 3, 4, 5]
