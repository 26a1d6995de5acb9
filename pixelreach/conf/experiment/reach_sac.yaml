# @package _global_
# SAC tuned to reach on the torque arm's point task within 300 episodes and a few minutes of
# 1-thread CPU:
#   python train.py +experiment=reach_sac reward=shaped
# (+experiment=reach_td3 is TD3's own tuning: agent=td3 here is refused, TD3 has no
# agent.target_entropy).
# The papers' SAC (256-256 nets, batch 256, 10^4 random steps) spends ~5 min of CPU on the random
# phase and its first updates alone; this arm has 7 state numbers and 2 torques, so smaller
# networks and batches learn as fast per step at a fraction of the cost.
defaults:
  - override /agent: sac
  - override /reward: shaped  # the tube's report reward does not apply; reward=... still wins

lr: 1.0e-3  # Adam per optimizer step; small nets tolerate the TD3 paper's rate
env:
  task: point  # bring the tip within goal_tolerance of a goal point (the lesson's task)
  control: torque  # the agents output joint torques (fractions of max_torque)
  obs: state  # joint angles rad, velocities rad/s, goal m: 7 numbers, no pixels
  # agent steps of 0.1 s: 10 s to reach; at 5 s the misses timed out just short
  # (docs/preset-choices.md has the runs behind each choice of this preset)
  max_steps: 100
agent:
  hidden_sizes: [64, 64]  # units per hidden layer, actor and each critic
  batch_size: 128  # transitions per update
  learning_starts: 1000  # agent steps of uniform random torques first (20-40 episodes)
  updates_per_step: 2  # gradient updates per agent step: 2 learned faster than 1
  # entropy the temperature aims for (nats): at the paper's -dim(A) = -2 the policy stays
  # noisy enough near the goal to miss the 5 cm tolerance
  target_entropy: -4.0
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: 1/(1-0.98) = 50 steps (5 s) of effective horizon
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
