"""The tube's pixels, as docsgen/tube_pixels.py finds them: what changes without the tube."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
from omegaconf import OmegaConf

from docsgen.tube_pixels import CAMERAS, FIELD, tube_mask


@pytest.mark.parametrize("name", list(CAMERAS)[:3])
def test_the_mask_is_the_teal_tube_and_the_scene_is_put_back(make_env, name):
    which, kwargs = CAMERAS[name]
    env = make_env(**FIELD, **kwargs)
    env.reset(seed=0, options={"target_radius": 1.1, "target_angle": 0.3})
    before = (env.world.tube_x, env.world.tube_y)
    frame, mask = tube_mask(env, which)
    assert 0 < mask.sum() < 40
    r, g, b = (frame[mask][:, i].astype(int) for i in range(3))
    assert np.all((g > r) & (b > r))  # the tube's teal, (0.01, 0.5, 0.5)
    assert (env.world.tube_x, env.world.tube_y) == before
    np.testing.assert_array_equal(getattr(env, which).frame(), frame)


@pytest.mark.parametrize(
    ("name", "preset"), [("top close", "side_top_close"), ("wrist", "side_wrist")]
)
def test_the_cameras_measured_are_the_presets(name, preset):
    ((label, (_, kwargs)),) = [(k, v) for k, v in CAMERAS.items() if k.startswith(name)]
    yaml = OmegaConf.load(resources.files("pixelreach.conf") / "cameras" / f"{preset}.yaml")
    assert OmegaConf.to_container(yaml.env.camera2) == kwargs["camera2"], label
