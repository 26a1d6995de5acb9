"""The report's accuracy measures, on outcome lists worked out by hand."""

import numpy as np
import pytest

from pixelreach.training.metrics import Tally, episodes_to, rolling_accuracy, window_accuracy


def test_episodes_to_is_the_first_full_window_at_the_threshold():
    wins = [False] * 20 + [True] * 100  # episodes 21..120 win
    # window n-99..n holds n-20 wins for 100 <= n <= 120: 80 % first at n = 100
    assert episodes_to(wins, 0.8) == 100
    assert episodes_to(wins, 0.9) == 110  # 90 wins in episodes 11..110
    assert episodes_to(wins, 1.0) == 120
    assert episodes_to(wins[:119], 1.0) is None  # never all 100


def test_episodes_to_needs_a_full_window():
    assert episodes_to([True] * 99, 0.5) is None
    assert episodes_to([True] * 100, 0.5) == 100
    assert episodes_to([True] * 10, 0.5, window=10) == 10


def test_episodes_to_counts_exact_thresholds_despite_float_rounding():
    wins = [True, False, False] * 40  # every window of 30 holds exactly 10 wins
    assert episodes_to(wins, 1 / 3, window=30) == 30


def test_rolling_and_window_accuracy_agree():
    rng = np.random.default_rng(0)
    wins = list(rng.random(250) < 0.6)
    rolling = rolling_accuracy(wins, 100)
    for n in (1, 50, 100, 101, 250):
        assert rolling[n - 1] == pytest.approx(window_accuracy(wins[:n], 100))
    assert window_accuracy([], 100) == 0.0


def test_tally_summary():
    tally = Tally(["win", "ground", "win", "timeout"])
    s = tally.summary()
    assert s["accuracy_last100"] == s["accuracy_cumulative"] == 0.5
    assert s["episodes_to_80"] is None
    assert tally.counts() == {"win": 2, "ground": 1, "timeout": 1}
