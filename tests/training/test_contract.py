"""The failure paths every registered agent gets through the agent contract: a divergence stops
in one line naming the agent's own knobs and keeps the last good checkpoint; a checkpoint with
NaN anywhere in the agent's state is refused by evaluate and by resume. Parametrized over the
registry and over every observation each agent reads, so a new agent inherits them without an
edit here."""

from __future__ import annotations

import dataclasses
import math
import shutil
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_module

from pixelreach.agent import AGENTS
from pixelreach.cli import resume
from pixelreach.env.registry import CONTROLS
from pixelreach.training import agents, checkpoint
from pixelreach.training.config import register, validate
from pixelreach.training.evaluate import EvalError
from pixelreach.training.evaluate import load as eval_load
from pixelreach.training.loop import NonFiniteError, train

KINDS = agents.kinds()
# (agent, observation): every kind each agent reads, so each input path meets the failures
# The DQN's state path is slow-marked: tests/dqn/test_state.py and the CLI oracle run cover it
# in the default suite, which must stay under 5 minutes on 2 cores.
CASES = [
    pytest.param(case, marks=pytest.mark.slow) if case == "dqn-state" else case
    for case in (f"{kind}-{obs}" for kind in KINDS for obs in AGENTS[kind].observations)
]
# Smaller than the defaults, where the agent has such a field: a few seconds a run.
SMALL = {
    "replay_size": 300,
    "batch_size": 8,
    "learning_starts": 8,
    "hidden_sizes": "[16,16]",
}


def tiny_overrides(kind: str, episodes: int = 3, obs: str | None = None) -> list[str]:
    """A tiny run of ``kind`` on ``obs`` (None: the agent's first observation kind)."""
    cls = AGENTS[kind]
    fields = {f.name for f in dataclasses.fields(cls.config_cls)}
    return [
        f"agent={kind}",
        f"env.control={next(c for c in CONTROLS if CONTROLS[c].actions == cls.actions)}",
        f"env.obs={obs or cls.observations[0]}",
        "env.max_steps=8",
        f"train.episodes={episodes}",
        "train.checkpoint_every=1",
        "train.video_episodes=0",
        "train.progress=false",
        *(f"agent.{k}={v}" for k, v in SMALL.items() if k in fields),
    ]


def tiny_cfg(case: str, episodes: int = 3):
    """The tiny run of ``case``: an agent kind, or "<kind>-<observation>"."""
    kind, _, obs = case.partition("-")
    register()
    with initialize_config_module("pixelreach.conf", version_base="1.3"):
        return validate(compose("config", overrides=tiny_overrides(kind, episodes, obs or None)))


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> dict[str, Path]:
    """A finished tiny run of each agent (its first observation kind, by its name alone) and
    of each agent and observation ("<kind>-<obs>")."""
    root = tmp_path_factory.mktemp("finished")
    cases = [c if isinstance(c, str) else c.values[0] for c in CASES]
    for case in cases:
        train(tiny_cfg(case), root / case)
    runs = {case: root / case for case in cases}
    return runs | {kind: runs[f"{kind}-{AGENTS[kind].observations[0]}"] for kind in KINDS}


@pytest.mark.parametrize("case", CASES)
def test_a_divergence_is_one_line_naming_the_agents_knobs_and_keeps_the_last_checkpoint(
    case, tmp_path, monkeypatch
):
    cls = AGENTS[case.partition("-")[0]]
    real = cls.learn

    def diverging(self):  # the loss turns NaN in the third episode
        out = real(self)
        return {"loss": math.nan, "q_mean": 0.0} if self.steps > 16 else out

    monkeypatch.setattr(cls, "learn", diverging)
    cfg = tiny_cfg(case)
    with pytest.raises(NonFiniteError) as err:
        train(cfg, tmp_path)
    message = str(err.value)
    assert "\n" not in message
    assert "the last good checkpoint (episode 2) is kept" in message, message
    # a setting likelier than the knobs is named instead of them (the original's raw pixels)
    advice = cls.divergence_causes(cfg.agent, cfg.env) or cls.divergence_knobs
    assert all(line in message for line in advice), message
    bundle = checkpoint.load(tmp_path)
    assert bundle["progress"]["episode"] == 2 and agents.unsound(bundle) == []


def _float_tensors(tree, keys=()):
    """The key paths of every floating-point tensor in a nested state."""
    if isinstance(tree, torch.Tensor):
        return [keys] if tree.is_floating_point() and tree.numel() else []
    if not isinstance(tree, (dict, list, tuple)):
        return []
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    return [p for k, v in items for p in _float_tensors(v, (*keys, k))]


def _spoilt_parts(kind: str, finished: dict[str, Path]) -> list[tuple]:
    """One float tensor under each top-level part of the agent's state: networks, optimizers,
    replay, recurrent state, whatever the agent keeps."""
    state = checkpoint.load(finished[kind])["agent"]
    first = {}
    for keys in _float_tensors(state):
        first.setdefault(keys[0], keys)
    return list(first.values())


@pytest.mark.parametrize("case", CASES)
def test_nan_anywhere_in_the_agent_state_is_refused_by_evaluate_and_resume(
    case, finished, tmp_path
):
    parts = _spoilt_parts(case, finished)
    tops = {keys[0] for keys in parts}
    assert "replay" in tops and len(tops) >= 3, parts  # networks, optimizers and replay at least
    for n, keys in enumerate(parts):
        run = tmp_path / str(n)
        shutil.copytree(finished[case], run)
        bundle = checkpoint.load(run)
        tensor = bundle["agent"]
        for key in keys:
            tensor = tensor[key]
        tensor[(0,) * tensor.dim()] = float("nan")  # any layout (conv weights are NHWC)
        path = ".".join(map(str, keys))
        checkpoint.save({k: v for k, v in bundle.items() if k != "format"}, run / "checkpoint.pt")
        before = (run / "checkpoint.pt").read_bytes()
        with pytest.raises(EvalError, match="NaN or inf") as err:
            eval_load(str(run))
        assert path in str(err.value) and "\n" not in str(err.value)
        with pytest.raises(checkpoint.CheckpointError, match="NaN or inf") as err:
            resume.check(run)
        assert path in str(err.value) and "\n" not in str(err.value)
        assert (run / "checkpoint.pt").read_bytes() == before


@pytest.mark.parametrize("case", CASES)
def test_a_sound_checkpoint_of_every_agent_passes_both(case, finished):
    eval_load(str(finished[case]))
    resume.check(finished[case])


@pytest.mark.slow  # two CLI runs; the in-process divergence test above covers every agent
@pytest.mark.parametrize("kind", ["sac", "td3"])
def test_a_real_divergence_of_sac_and_td3_is_one_line_with_their_knobs(kind, tmp_path):
    """lr=1e9 diverges for real, within the first updates (this once ended in a traceback)."""
    from tests.training.conftest import one_line_error, run_cli

    args = ["+experiment=debug_sac", f"agent={kind}", "lr=1e9", "train.episodes=20"]
    proc = run_cli("train.py", *args, f"hydra.run.dir={tmp_path / 'run'}")
    assert proc.returncode == 1
    line = one_line_error(proc)
    assert "non-finite loss" in line and f"agent={kind}'s knobs" in line, line
    assert all(knob in line for knob in AGENTS[kind].divergence_knobs[1:]), line


def test_resume_refuses_a_checkpoint_of_another_agents_run(finished, tmp_path):
    """In process: the DQN run's directory, with the record of its start that Hydra writes."""
    from omegaconf import OmegaConf

    run = tmp_path / "dqn"
    shutil.copytree(finished["dqn"], run)
    (run / ".hydra").mkdir()
    OmegaConf.save(OmegaConf.structured(tiny_cfg("dqn")), run / ".hydra" / "config.yaml")
    resume.check(run)  # its own checkpoint: accepted
    shutil.copyfile(finished["sac"] / "checkpoint.pt", run / "checkpoint.pt")
    with pytest.raises(checkpoint.CheckpointError, match="another run's: agent.kind='sac'"):
        resume.check(run)


@pytest.mark.slow  # two CLI runs; the test above checks the rule in process
def test_a_checkpoint_of_another_run_is_refused_and_the_run_dir_is_untouched(finished, tmp_path):
    """A SAC checkpoint copied into a DQN run's directory: resuming it would rewrite the DQN
    run's history with the SAC run's."""
    from tests.training.conftest import one_line_error, run_cli, tree

    dqn = tmp_path / "dqn"
    proc = run_cli("train.py", *tiny_overrides("dqn", episodes=2), f"hydra.run.dir={dqn}")
    assert proc.returncode == 0, proc.stderr
    shutil.copyfile(finished["sac"] / "checkpoint.pt", dqn / "checkpoint.pt")
    before = tree(dqn)
    proc = run_cli("train.py", f"train.resume={dqn}")
    assert proc.returncode == 2
    line = one_line_error(proc)
    assert "its checkpoint is another run's: agent.kind='sac'" in line, line
    assert tree(dqn) == before


@pytest.mark.parametrize("case", CASES)
def test_a_state_gone_non_finite_is_never_saved_over_the_last_good_checkpoint(
    case, tmp_path, monkeypatch
):
    """NaN in the agent's state with finite losses (an optimizer moment, a replay reward): the
    next checkpoint is refused, and the one before it stays."""
    cls = AGENTS[case.partition("-")[0]]
    real = cls.state_dict

    def spoilt(self):
        state = real(self)
        if self.steps > 16:  # from the third episode on
            keys = _float_tensors(state)[0]
            tensor = state
            for key in keys:
                tensor = tensor[key]
            tensor[(0,) * tensor.dim()] = float("nan")
        return state

    monkeypatch.setattr(cls, "state_dict", spoilt)
    with pytest.raises(
        NonFiniteError, match="not saved; the last good checkpoint .episode 2. is kept"
    ):
        train(tiny_cfg(case), tmp_path)
    bundle = checkpoint.load(tmp_path)
    assert bundle["progress"]["episode"] == 2 and agents.unsound(bundle) == []
