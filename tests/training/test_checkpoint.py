"""Checkpoints are data: a crafted pickle is refused unread, broken files are one line."""

import pickle
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from pixelreach.training import checkpoint

ROOT = Path(__file__).resolve().parents[2]


class Payload:
    """Unpickling this runs ``touch <marker>``: what a malicious checkpoint would do."""

    def __init__(self, marker: Path):
        self.marker = marker

    def __reduce__(self):
        return (subprocess.call, (["touch", str(self.marker)],))


def crafted(tmp_path: Path) -> tuple[Path, Path]:
    marker = tmp_path / "pwned"
    run = tmp_path / "run"
    run.mkdir()
    with open(run / checkpoint.FILENAME, "wb") as f:
        pickle.dump({"format": checkpoint.FORMAT, "agent": Payload(marker)}, f)
    return run, marker


def test_a_crafted_pickle_is_refused_and_never_runs(tmp_path):
    run, marker = crafted(tmp_path)
    with pytest.raises(checkpoint.CheckpointError, match="not plain data"):
        checkpoint.load(run)
    assert not marker.exists()


@pytest.mark.parametrize(
    "script, argument", [("train.py", "train.resume"), ("evaluate.py", "checkpoint")]
)
def test_the_cli_refuses_a_crafted_pickle_in_one_line(tmp_path, script, argument):
    run, marker = crafted(tmp_path)
    proc = subprocess.run(
        [sys.executable, script, f"{argument}={run}"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "not plain data" in proc.stderr
    assert not marker.exists()


def test_plain_data_round_trips(tmp_path):
    bundle = {
        k: {"x": torch.arange(3), "n": 1, "s": "a", "l": [1.5, None]} for k in checkpoint.KEYS
    }
    del bundle["format"]
    path = checkpoint.save(bundle, tmp_path / checkpoint.FILENAME)
    back = checkpoint.load(path.parent)
    assert back["format"] == checkpoint.FORMAT
    assert torch.equal(back["agent"]["x"], torch.arange(3)) and back["env"]["l"] == [1.5, None]


@pytest.mark.parametrize(
    "content, why",
    [
        (b"", "not a readable checkpoint"),
        (b"\x80\x04random bytes", "not a readable checkpoint"),
    ],
)
def test_broken_files_are_one_reason(tmp_path, content, why):
    path = tmp_path / checkpoint.FILENAME
    path.write_bytes(content)
    with pytest.raises(checkpoint.CheckpointError, match=why):
        checkpoint.load(path)


def test_truncated_wrong_format_and_missing_keys(tmp_path):
    bundle = {k: 0 for k in checkpoint.KEYS if k != "format"}
    path = checkpoint.save(bundle, tmp_path / "a.pt")
    path.write_bytes(path.read_bytes()[:40])
    with pytest.raises(checkpoint.CheckpointError, match="not a readable checkpoint"):
        checkpoint.load(path)
    torch.save({"format": 1}, tmp_path / "b.pt")
    with pytest.raises(checkpoint.CheckpointError, match="format 2"):
        checkpoint.load(tmp_path / "b.pt")
    torch.save({"format": checkpoint.FORMAT, "agent": {}}, tmp_path / "c.pt")
    with pytest.raises(checkpoint.CheckpointError, match="without env, progress, rng, config"):
        checkpoint.load(tmp_path / "c.pt")


def test_rng_states_round_trip_as_data(tmp_path):
    import random

    import numpy as np

    states = checkpoint.rng_states()
    draws = (random.random(), np.random.rand(), torch.rand(1).item())
    torch.save(states, tmp_path / "rng.pt")
    checkpoint.restore_rng(torch.load(tmp_path / "rng.pt", weights_only=True))
    assert (random.random(), np.random.rand(), torch.rand(1).item()) == draws
