"""The original agent's figures through its presets, as digests to pin across refactors.

    PYTHONPATH=<a checkout> python tests/dqn/original_figures.py OUT.json

computes them with whichever pixelreach is imported (original_figures.json was recorded that
way from the commit it names). Each case is composed through Hydra as a user would, so the
presets are part of what is pinned. Two digests per case:

- "agent": the composed agent on the dot env (40x40 frames, for bn_train_acting), 60 seeded
  steps: actions, losses, mean Q, every final weight;
- "train": ``python -m pixelreach train`` for 3 episodes: episodes.csv, results.json without
  its timings and config, and the checkpoint's online weights.

Bits follow the kernels, so each set is keyed by tests/golden's kernel fingerprints. This file
imports no test module by name, so that an older checkout's pixelreach can run it.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

# name -> the overrides that compose it
CASES = {
    "original": ["+experiment=original"],
    "all_lstm": ["+quirks=all", "agent.use_lstm=true", "agent.lstm_size=8"],
    "none": ["+quirks=none"],
    "lazy_head": ["+quirks=lazy_head"],
    "lazy_head_lstm": ["+quirks=lazy_head", "agent.use_lstm=true", "agent.lstm_size=8"],
    "late_transitions": ["+quirks=late_transitions"],
    "bootstrap_terminal": ["+quirks=bootstrap_terminal"],
    "bn_train_acting": ["+quirks=bn_train_acting"],
    "raw_input": ["+quirks=raw_input"],
    "lstm_greedy_only": ["+quirks=lstm_greedy_only", "agent.use_lstm=true", "agent.lstm_size=8"],
    "original_accuracy": ["+quirks=original_accuracy"],
    "s2h_arm": ["+student=s2h_arm", "agent.lstm_size=8", "agent.batch_size=8"],
}
TRAINED = ("original", "late_transitions", "lazy_head_lstm")  # the slow digest, for these
TRAIN_ARGS = ["train.episodes=3", "train.video_episodes=0", "train.progress=false"]
UNTIMED = ("wall_seconds", "steps_per_second", "eval_wall_seconds", "config", "greedy_videos")


def composed_agent_cfg(overrides: list[str]):
    from hydra import compose, initialize_config_module

    from pixelreach.training.config import register, validate

    register()
    with initialize_config_module(config_module="pixelreach.conf", version_base="1.3"):
        return validate(compose("config", overrides=overrides)).agent


def dot_env():
    spec = Path(__file__).with_name("fake_env.py")
    namespace: dict = {}
    exec(compile(spec.read_text(), str(spec), "exec"), namespace)
    return namespace["DotLineEnv"](size=40)


def agent_digest(overrides: list[str], steps: int = 60) -> str:
    import torch

    from pixelreach.training import agents

    env = dot_env()
    agent = agents.make_agent(composed_agent_cfg(overrides), env, "cpu", seed=3)
    h = hashlib.sha256()
    obs, _ = env.reset(seed=2)
    agent.begin_episode(obs)
    for _ in range(steps):
        action = agent.act(obs)
        obs, reward, terminated, truncated, _ = env.step(action)
        agent.observe(action, reward, obs, terminated, truncated)
        figures = agent.learn()
        if figures:  # the figures an update reported when this was recorded, not later ones
            figures = {k: figures[k] for k in ("loss", "q_mean")}
        h.update(repr((action, figures)).encode())
        if terminated or truncated:
            obs, _ = env.reset()
            agent.begin_episode(obs)
    h.update(repr(agent.act(obs, greedy=True)).encode())
    for name, tensor in agent.online.state_dict().items():
        h.update(name.encode() + tensor.detach().cpu().contiguous().numpy().tobytes())
    assert torch.get_num_threads() == 1
    return h.hexdigest()[:16]


def train_digest(overrides: list[str], run_dir: Path) -> str:
    import torch

    cmd = [sys.executable, "-m", "pixelreach", "train", *overrides, *TRAIN_ARGS]
    subprocess.run([*cmd, f"hydra.run.dir={run_dir}"], check=True, capture_output=True)
    h = hashlib.sha256((run_dir / "episodes.csv").read_bytes())
    results = json.loads((run_dir / "results.json").read_text())
    figures = {k: v for k, v in results.items() if k not in UNTIMED}
    h.update(json.dumps(figures, sort_keys=True).encode())
    bundle = torch.load(run_dir / "checkpoint.pt", map_location="cpu", weights_only=True)
    for name, tensor in bundle["agent"]["online"].items():
        h.update(name.encode() + tensor.contiguous().numpy().tobytes())
    return h.hexdigest()[:16]


def fingerprints() -> dict[str, str]:
    spec = Path(__file__).parents[1] / "golden" / "fingerprint.py"
    namespace: dict = {"__name__": "fingerprint"}
    exec(compile(spec.read_text(), str(spec), "exec"), namespace)
    return {kind: namespace[f"{kind}_fingerprint"]() for kind in ("numpy", "torch")}


def compute(tmp: Path) -> dict[str, dict[str, str]]:
    import torch

    torch.set_num_threads(1)
    out = {"agent": {name: agent_digest(o) for name, o in CASES.items()}, "train": {}}
    for name in TRAINED:
        out["train"][name] = train_digest(CASES[name], tmp / name)
    return out


if __name__ == "__main__":
    import tempfile

    import pixelreach

    with tempfile.TemporaryDirectory() as tmp:
        digests = compute(Path(tmp))
    record = {"pixelreach": str(Path(pixelreach.__file__).parents[1]), "digests": digests}
    record["fingerprints"] = fingerprints()
    Path(sys.argv[1]).write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))
