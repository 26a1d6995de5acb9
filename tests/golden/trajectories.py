"""The seeded rollouts that the golden digests and the behaviour guard are taken from.

This file is also run by record.py against a worktree of the reference commit, so it imports
only what that commit has too: the env's constructor and info keys, and the DQN tests'
``seeded_run``. It must not import ``tests.golden`` by name."""

from __future__ import annotations

import hashlib

import numpy as np

from pixelreach.env import PixelReachEnv

# The env configurations each golden digest and guard trajectory is taken for.
ENV_CONFIGS = {
    "default": {},
    "randomized": {"target_randomize": True},
    "velocity_dof3": {"control": "velocity", "dof": 3},
    "torque_state": {"control": "torque", "obs": "state"},
}
# The agent configurations (tests/dqn/test_quirks.py's seeded_run on the tiny dot env).
AGENT_CONFIGS = {
    "dqn": {},
    "lstm": {"use_lstm": True, "lstm_size": 8},
    "target-double-adam": {"target_update": 5, "double_dqn": True, "optimizer": "Adam"},
}
SEED, STEPS = 7, 200


def random_action(env, rng: np.random.Generator):
    if env.cfg.control == "torque":
        return rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
    return int(rng.integers(env.action_space.n))


def env_rollout(env: PixelReachEnv, seed: int = SEED, steps: int = STEPS) -> list[dict]:
    """One record per observation of ``steps`` seeded random actions, resets included."""
    rng = np.random.default_rng(seed)
    records = []

    def record(obs, info, reward=None, terminated=False, truncated=False):
        records.append(
            {
                "obs": np.array(obs),
                "outcome": info["outcome"],
                "step": info["step"],
                "target_x": info["target_x"],
                "distance": info["distance"],
                "tip_speed": info["tip_speed"],
                "angles": np.asarray(info["angles"], np.float64),
                "reward": reward,
                "terminated": terminated,
                "truncated": truncated,
            }
        )

    record(*env.reset(seed=seed))
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(random_action(env, rng))
        record(obs, info, float(reward), bool(terminated), bool(truncated))
        if terminated or truncated:
            record(*env.reset())
    return records


def env_digest(records: list[dict]) -> str:
    """sha256 over a rollout's bits, hashed exactly as the first golden sets were."""
    h = hashlib.sha256()
    for r in records:
        h.update(np.ascontiguousarray(r["obs"]).tobytes())
        h.update(repr((r["outcome"], r["step"], r["target_x"])).encode())
        h.update(np.array([r["distance"], r["tip_speed"]], np.float64).tobytes())
        h.update(r["angles"].tobytes())
        if r["reward"] is not None:
            flags = bytes([r["terminated"], r["truncated"]])
            h.update(np.array([r["reward"]], np.float64).tobytes() + flags)
    return h.hexdigest()


def agent_trajectory(name: str, **change) -> dict:
    """Actions, learn() figures and the final parameter sum of the DQN's 14 seeded steps
    (``change``: DQNConfig fields on top of the configuration, to test the guard)."""
    from tests.dqn.test_quirks import seeded_run

    actions, results, agent = seeded_run(**{**AGENT_CONFIGS[name], **change})
    learned = [r for r in results if r is not None]
    return {
        "actions": [int(a) for a in actions],
        "loss": [float(r["loss"]) for r in learned],
        "q_mean": [float(r["q_mean"]) for r in learned],
        "param_sum": sum(p.double().sum().item() for p in agent.online.parameters()),
    }


def agent_digest(traj: dict) -> str:
    """The first golden sets' digest: losses and mean Q to 5 significant digits."""
    losses = [f"{a:.5g},{b:.5g}" for a, b in zip(traj["loss"], traj["q_mean"], strict=True)]
    text = f"{traj['actions']}|{losses}|{traj['param_sum']:.5g}"
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def compute_all() -> dict:
    """Every env rollout and agent trajectory, as the record command stores them."""
    import torch

    torch.set_num_threads(1)  # as the agent tests run (tests/dqn/conftest.py)
    env_runs = {}
    for name, kwargs in ENV_CONFIGS.items():
        env = PixelReachEnv(**kwargs)
        try:
            env_runs[name] = env_rollout(env)
        finally:
            env.close()
    return {"env": env_runs, "agent": {name: agent_trajectory(name) for name in AGENT_CONFIGS}}


# -- the behaviour guard's reference: plain arrays in one .npz, loaded without pickle ---------

FLOATS = ("target_x", "distance", "tip_speed", "angles", "reward")


def env_arrays(records: list[dict]) -> dict[str, np.ndarray]:
    """A rollout as stacked arrays (a reset's reward is NaN, its outcome "none")."""
    out = {
        "obs": np.stack([r["obs"] for r in records]),
        "outcome": np.array([r["outcome"] or "none" for r in records]),
        "step": np.array([r["step"] for r in records]),
        "terminated": np.array([r["terminated"] for r in records]),
        "truncated": np.array([r["truncated"] for r in records]),
    }
    for key in FLOATS:
        out[key] = np.array([np.nan if r[key] is None else r[key] for r in records], np.float64)
    return out


def save_guard(runs: dict, path) -> None:
    arrays = {}
    for name, records in runs["env"].items():
        arrays.update({f"env/{name}/{k}": v for k, v in env_arrays(records).items()})
    for name, traj in runs["agent"].items():
        arrays.update({f"agent/{name}/{k}": np.asarray(v) for k, v in traj.items()})
    np.savez_compressed(path, **arrays)


def load_guard(path) -> dict:
    with np.load(path, allow_pickle=False) as data:
        guard: dict = {"env": {}, "agent": {}}
        for key in data.files:
            kind, name, field = key.split("/")
            guard[kind].setdefault(name, {})[field] = data[key]
    return guard
