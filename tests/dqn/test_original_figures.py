"""agent=dqn_original through its presets computes what the DQN's quirk switches did: each
case's digest equals the one recorded from the code before the split (original_figures.json),
on machines whose kernels are the recording machine's; others skip."""

import json
from pathlib import Path

import pytest
import torch

from tests.golden.fingerprint import numpy_fingerprint, torch_fingerprint

from .original_figures import CASES, TRAINED, agent_digest, train_digest

RECORD = json.loads(Path(__file__).with_name("original_figures.json").read_text())


@pytest.fixture(scope="module")
def recorded():
    """The digests recorded on this machine's kernels; a skip where none were."""
    here = {"numpy": numpy_fingerprint(), "torch": torch_fingerprint()}
    for entry in RECORD["sets"]:
        if entry["fingerprints"] == here:
            return entry["digests"]
    pytest.skip(f"kernel fingerprints {here}: none recorded (original_figures.py records them)")


def test_every_case_is_recorded():
    for entry in RECORD["sets"]:
        assert set(entry["digests"]["agent"]) == set(CASES)
        assert set(entry["digests"]["train"]) == set(TRAINED)


@pytest.mark.parametrize("name", list(CASES))
def test_the_composed_agent_computes_the_recorded_figures(name, recorded):
    torch.set_num_threads(1)  # as recorded
    assert agent_digest(CASES[name]) == recorded["agent"][name]


@pytest.mark.parametrize(
    "name", [n if n == "original" else pytest.param(n, marks=pytest.mark.slow) for n in TRAINED]
)
def test_a_training_run_gives_the_recorded_figures(name, tmp_path, recorded):
    assert train_digest(CASES[name], tmp_path / name) == recorded["train"][name]
