# @package _global_
# SAC tuned to reach on the torque arm within 300 episodes and a few minutes of 1-thread CPU:
#   python train.py +experiment=reach_sac env.task=point reward=shaped
# The papers' SAC (256-256 nets, batch 256, 10^4 random steps) spends ~5 min of CPU on the random
# phase and its first updates alone; this arm has 7 state numbers and 2 torques, so smaller
# networks and batches learn as fast per step at a fraction of the cost.
defaults:
  - override /agent: sac

lr: 1.0e-3  # Adam per optimizer step; small nets tolerate the TD3 paper's rate
env:
  control: torque
  obs: state
  max_steps: 50  # agent steps of 0.1 s: 5 s to reach
agent:
  hidden_sizes: [64, 64]  # units per hidden layer, actor and each critic
  batch_size: 128  # transitions per update
  learning_starts: 1000  # agent steps of uniform random torques first (20 episodes)
  updates_per_step: 1  # gradient updates per agent step
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: a 5 s horizon is ~50 steps, 1/(1-0.98) = 50
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
