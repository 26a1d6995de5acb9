# @package _global_
# SAC tuned to reach on the torque arm's point task within 300 episodes and a few minutes of
# 1-thread CPU:
#   python train.py +experiment=reach_sac reward=shaped
# (agent=td3 after it swaps the agent; +experiment=reach_td3 is TD3's own tuning).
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
  max_steps: 50  # agent steps of 0.1 s: 5 s to reach
agent:
  hidden_sizes: [64, 64]  # units per hidden layer, actor and each critic
  batch_size: 128  # transitions per update
  learning_starts: 1000  # agent steps of uniform random torques first (20-40 episodes)
  # Gradient updates per agent step: with 2, the last 100 of 300 episodes reached 0.89 (seed 0)
  # and 0.69 (seed 1); with 1, 0.66 (seed 0). Short of the 0.95 target (docs/lesson.md); the
  # env's 12 physics substeps cost about as much CPU as a 64-64 update. Tried on seed 0 and
  # worse: alpha_init 0.1 (0.59, with 2 updates 0.60), and gamma 0.95 with it (0.79).
  updates_per_step: 2
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: a 5 s horizon is ~50 steps, 1/(1-0.98) = 50
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
