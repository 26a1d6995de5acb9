"""Cases decided in issue 40 beside the classes: an empty ``train.resume`` is refused, and a
state run's camera keys are kept (docs/checkpoints.md says why)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pixelreach.cli import checks
from pixelreach.env import PixelReachEnv
from pixelreach.training.config import register

from .conftest import TINY

DOCS = Path(__file__).resolve().parents[2] / "docs" / "checkpoints.md"


@pytest.mark.parametrize("value", ["''", "' '", "'',''"])
def test_an_empty_train_resume_is_refused_in_one_line_not_a_new_run(tmp_path, value):
    register()
    run = tmp_path / "run"
    flag = ["-m"] if "," in value else []
    with pytest.raises(checks.Refused) as err:
        checks.prepare([*flag, *TINY, f"train.resume={value}", f"hydra.run.dir={run}"])
    line = str(err.value)
    assert line.startswith("bad config: train.resume=") and "names no run" in line, line
    assert "\n" not in line and not run.exists()


def test_a_state_runs_camera_pose_frames_its_videos_and_the_docs_say_so():
    """env.camera on env.obs=state is not unused: render() (a state run's videos) is its view."""
    views = []
    for eye in ([0.5, -3.0, 0.85], [0.5, -2.0, 1.5]):
        env = PixelReachEnv(obs="state", render_mode="rgb_array", camera={"eye": eye})
        env.reset(seed=0)
        views.append(env.render())
        env.close()
    assert views[0].shape == views[1].shape and not np.array_equal(*views)
    text = " ".join(DOCS.read_text().split())
    assert "A state run keeps its camera keys" in text
    assert "`train.resume=''` is refused" in text
