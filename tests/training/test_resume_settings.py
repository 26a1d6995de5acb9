"""A resume's train.* settings: the run's own, but for the keys the command line names."""

import pytest

from pixelreach.checks import ConfigError
from pixelreach.cli.resume import named_train_keys
from pixelreach.training.config import TrainConfig, train_settings


def test_the_train_keys_a_command_line_names():
    overrides = ["train.episodes=3", "+train.eval_every=5", "~train.video_episodes", "seed=1"]
    overrides += ["+experiment=task_2d", "env.train_x=1", "train.resume=/a/b=c"]
    assert named_train_keys(overrides) == {"episodes", "eval_every", "video_episodes", "resume"}


def test_named_keys_win_and_the_rest_are_the_runs_own():
    saved = TrainConfig(episodes=100, eval_every=50, eval_episodes=25, curriculum=True)
    caller = TrainConfig(episodes=300, resume="/runs/a")  # eval_every etc. at their defaults
    merged = train_settings(saved, caller, frozenset({"episodes"}))
    assert (merged.episodes, merged.resume) == (300, "/runs/a")
    assert (merged.eval_every, merged.eval_episodes, merged.curriculum) == (50, 25, True)
    assert train_settings(saved, caller, None) == caller  # a call from Python: all the caller's


def test_a_named_key_that_breaks_the_runs_own_settings_is_refused_by_name():
    saved = TrainConfig(eval_every=50, curriculum=True)
    with pytest.raises(ConfigError, match=r"train\.curriculum.*eval_every > 0"):
        train_settings(saved, TrainConfig(eval_every=0), frozenset({"eval_every"}))
