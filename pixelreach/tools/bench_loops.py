"""The learner benchmarks with an env in the loop: pixelreach's DQN against Stable-Baselines3's at
SB3's settings, and the LSTM agent's steps/s. Each loop advances in timed blocks of env steps,
the blocks of all variants interleaved."""

from __future__ import annotations

import statistics
import time
from typing import Any

import torch

from pixelreach.dqn import DQNAgent, DQNConfig
from pixelreach.tools.bench_env import interleave

# SB3's DQN defaults where they shape the cost, and what pixelreach needs to match them.
SB3_COMMON = {"batch_size": 32, "buffer_size": 10_000, "learning_starts": 200, "gamma": 0.99}
SB3_EPS = 0.05  # fixed ε on both sides: a random step skips the forward pass in both
LSTM_FAST = {"use_lstm": True, "seq_len": 8, "burn_in": 4, "batch_size": 4}


class EnvLoop:
    """pixelreach's training loop around one agent and one env, advanced in blocks of steps."""

    def __init__(self, agent: DQNAgent, env) -> None:
        self.agent, self.env = agent, env
        obs, _ = env.reset(seed=0)
        agent.begin_episode(obs)
        self.obs = obs

    def steps(self, n: int) -> float:
        """Run n agent steps; seconds per step."""
        agent, env = self.agent, self.env
        t0 = time.perf_counter()
        for _ in range(n):
            action = agent.act(self.obs)
            self.obs, reward, terminated, truncated, _ = env.step(action)
            agent.observe(action, reward, self.obs, terminated, truncated)
            agent.learn()
            if terminated or truncated:
                self.obs, _ = env.reset()
                agent.begin_episode(self.obs)
        return (time.perf_counter() - t0) / n

    def timed_steps(self, n: int) -> dict[str, float]:
        """Run n agent steps timing each part: ms per step of act, the env (steps and resets)
        and the update (storing the transition and learn())."""
        agent, env, clock = self.agent, self.env, time.perf_counter
        act = env_s = update = 0.0
        for _ in range(n):
            t0 = clock()
            action = agent.act(self.obs)
            t1 = clock()
            self.obs, reward, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                next_obs, _ = env.reset()
            t2 = clock()
            agent.observe(action, reward, self.obs, terminated, truncated)
            agent.learn()
            t3 = clock()
            if terminated or truncated:
                self.obs = next_obs
                agent.begin_episode(self.obs)
            act, env_s, update = act + t1 - t0, env_s + t2 - t1, update + t3 - t2
        return {name: round(t / n * 1e3, 3) for name, t in
                (("update_ms", update), ("act_ms", act), ("env_step_ms", env_s))}  # fmt: skip


def make_env():
    import gymnasium as gym

    import pixelreach  # noqa: F401  (registers PixelReach-v0)

    return gym.make("PixelReach-v0")


def sb3_like_agent(env, **speed: Any) -> DQNAgent:
    """pixelreach's agent at SB3 DQN's settings (fixed ε as in the SB3 runs here)."""
    cfg = DQNConfig(
        optimizer="Adam",
        lr=1e-4,
        batch_size=SB3_COMMON["batch_size"],
        replay_size=SB3_COMMON["buffer_size"],
        learning_starts=SB3_COMMON["learning_starts"],
        gamma=SB3_COMMON["gamma"],
        target_update=10_000,  # SB3's target_update_interval (one update per step here)
        grad_clip="norm",
        grad_clip_value=10.0,  # SB3's max_grad_norm
        eps_start=SB3_EPS,
        eps_end=SB3_EPS,
        **speed,
    )
    return DQNAgent(env.observation_space, env.action_space, cfg, device="cpu", seed=0)


def sb3_model(env, like_for_like: bool):
    from stable_baselines3 import DQN
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    from pixelreach.dqn.network import QNetwork

    class PixelReachTrunk(BaseFeaturesExtractor):
        """pixelreach's conv trunk (3 conv+BN+ReLU blocks, 800 features at 64x64)."""

        def __init__(self, observation_space, features_dim: int = 800) -> None:
            c, h, w = observation_space.shape
            trunk = QNetwork((c, h, w), 1).trunk
            super().__init__(observation_space, QNetwork((c, h, w), 1).feature_size)
            self.trunk = trunk

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            return self.trunk(x)

    policy_kwargs = (
        {"features_extractor_class": PixelReachTrunk, "net_arch": []} if like_for_like else None
    )
    return DQN(
        "CnnPolicy",
        env,
        learning_rate=1e-4,
        buffer_size=SB3_COMMON["buffer_size"],
        learning_starts=SB3_COMMON["learning_starts"],
        batch_size=SB3_COMMON["batch_size"],
        gamma=SB3_COMMON["gamma"],
        train_freq=1,
        gradient_steps=1,
        target_update_interval=10_000,
        exploration_initial_eps=SB3_EPS,
        exploration_final_eps=SB3_EPS,
        policy_kwargs=policy_kwargs,
        device="cpu",
        seed=0,
        verbose=0,
    )


class SB3Loop:
    """SB3's own learn() loop, advanced in blocks of env steps."""

    def __init__(self, model) -> None:
        self.model = model
        self.first = True

    def steps(self, n: int) -> float:
        t0 = time.perf_counter()
        self.model.learn(n, reset_num_timesteps=self.first)
        self.first = False
        return (time.perf_counter() - t0) / n


def bench_sb3(repeats: int, block_steps: int, threads: int = 2) -> dict[str, Any]:
    torch.set_num_threads(threads)
    loops: dict[str, Any] = {}
    env_pr = [make_env() for _ in range(2)]
    loops["pixelreach fp32"] = EnvLoop(sb3_like_agent(env_pr[0]), env_pr[0])
    loops["pixelreach bf16 + fused Adam"] = EnvLoop(
        sb3_like_agent(env_pr[1], bf16=True, fused_optimizer=True), env_pr[1]
    )
    try:
        loops["SB3 default CnnPolicy (NatureCNN)"] = SB3Loop(sb3_model(make_env(), False))
        loops["SB3 + pixelreach net"] = SB3Loop(sb3_model(make_env(), True))
        sb3 = True
    except ImportError:  # stable-baselines3 is the optional extra `sb3`
        sb3 = False
    warm = SB3_COMMON["learning_starts"] + 20  # past learning_starts: every step updates
    for loop in loops.values():
        loop.steps(warm)
    times = interleave(
        {n: (lambda lp=loop: lp.steps(block_steps)) for n, loop in loops.items()}, repeats
    )
    rates = {n: round(1.0 / statistics.median(ts), 1) for n, ts in times.items()}
    out: dict[str, Any] = {
        "threads": threads,
        "env_steps_each": warm + repeats * block_steps,
        "timed_steps_each": repeats * block_steps,
        "steps_per_s": rates,
        "settings": {
            **SB3_COMMON,
            "optimizer": "Adam",
            "train_freq": 1,
            "gradient_steps": 1,
            "target_update_interval": 10_000,
            "epsilon": SB3_EPS,
        },
    }
    if sb3:
        ref = times["SB3 default CnnPolicy (NatureCNN)"]
        like = times["SB3 + pixelreach net"]
        out["speedup_vs_sb3_default"] = {
            n: round(statistics.median(r / t for r, t in zip(ref, ts, strict=True)), 2)
            for n, ts in times.items()
        }
        out["speedup_vs_sb3_like_for_like"] = {
            n: round(statistics.median(r / t for r, t in zip(like, ts, strict=True)), 2)
            for n, ts in times.items()
        }
    else:
        out["sb3"] = "not installed: pip install -e '.[sb3]'"
    for env in env_pr:
        env.close()
    return out


def bench_lstm(repeats: int, block_steps: int, threads: int = 1) -> dict[str, Any]:
    torch.set_num_threads(threads)
    variants = {
        "lstm defaults (seq_len 8, batch 8)": {"use_lstm": True},
        "lstm seq_len 8, burn_in 4, batch 4": LSTM_FAST,
        "lstm seq_len 8, burn_in 4, batch 4, bf16": {**LSTM_FAST, "bf16": True},
    }
    loops = {}
    envs = []
    for name, kw in variants.items():
        env = make_env()
        envs.append(env)
        loops[name] = EnvLoop(
            DQNAgent(env.observation_space, env.action_space, DQNConfig(**kw), seed=0), env
        )
    for loop in loops.values():
        loop.steps(20)
    times = interleave(
        {n: (lambda lp=loop: lp.steps(block_steps)) for n, loop in loops.items()}, repeats
    )
    for env in envs:
        env.close()
    return {
        "threads": threads,
        "configs": variants,
        "steps_per_s": {n: round(1.0 / statistics.median(ts), 1) for n, ts in times.items()},
    }
