"""Regression guard on the real task (slow: `make test-slow`); the measured learning claims are
`make bench-learn`'s, not this test's."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from pixelreach.training.config import register, validate
from pixelreach.training.loop import train

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_defaults_reach_the_arm_rubric_from_pixels(tmp_path):
    """Seed 0, bar 150 episodes: each of `make bench-learn`'s 5 seeds reached 90 % at episode
    100, the first episode the 100-episode window allows, so other kernels have 50 to spare."""
    register()
    overrides = ["objective=arm", "train.episodes=150", "train.video_episodes=0"]
    with initialize_config_dir(config_dir=str(ROOT / "pixelreach" / "conf"), version_base="1.3"):
        cfg = validate(compose("config", overrides=[*overrides, "train.progress=false"]))
    results = train(cfg, tmp_path)
    assert results["episodes_to_90"] is not None and results["episodes_to_90"] <= 150
