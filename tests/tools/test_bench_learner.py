"""The learner benchmark's pieces run, cheaply (the figures themselves are never asserted)."""

import torch

from pixelreach.dqn import DQNConfig
from pixelreach.tools import bench_learner, bench_loops
from pixelreach.tools.bench import build_parser
from pixelreach.tools.filled import filled_agent


def test_learner_subcommand_is_registered():
    args = build_parser().parse_args(["learner", "--no-sb3", "--repeats", "2"])
    assert args.func is bench_learner.cmd_learner and args.no_sb3 and args.repeats == 2


def test_update_and_act_benchmarks_report_every_variant():
    update = bench_learner.bench_update(repeats=1, updates=1)
    assert set(update["ms"]) == set(bench_learner.UPDATE_VARIANTS)
    assert all(ms > 0 for ms in update["ms"].values())
    act = bench_learner.bench_act(repeats=1, calls=2)
    assert set(act["ms"]) == {"act (greedy)", "forward no_grad", "forward inference_mode"}


def test_filled_agent_learns_at_once():
    agent = filled_agent(DQNConfig(use_lstm=True, seq_len=4, burn_in=2))
    assert agent.learn() is not None


def test_filled_agent_takes_two_camera_frames_with_every_component():
    cfg = DQNConfig(frame_stack=2, n_step=3, dueling=True, augment_shift=2, prioritized=True)
    agent = filled_agent(cfg, frame=(64, 64, 6))
    assert agent.replay.frames.shape[1:] == (64, 64, 6)
    assert agent.online.trunk.conv1.in_channels == 12 and agent.learn() is not None


def test_env_loop_benchmarks_report_every_variant():
    lstm = bench_loops.bench_lstm(repeats=1, block_steps=2)
    assert len(lstm["steps_per_s"]) == 3 and all(r > 0 for r in lstm["steps_per_s"].values())
    torch.set_num_threads(1)  # bench_lstm sets the threads it runs with
    env = bench_loops.make_env()
    loop = bench_loops.EnvLoop(bench_loops.sb3_like_agent(env), env)
    assert loop.steps(3) > 0 and loop.agent.steps == 3
    parts = loop.timed_steps(4)
    assert set(parts) == {"update_ms", "act_ms", "env_step_ms"} and loop.agent.steps == 7
    assert all(ms > 0 for ms in parts.values())
