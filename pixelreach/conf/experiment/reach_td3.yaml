# @package _global_
# TD3 on the torque arm's point task, beside +experiment=reach_sac (same env, nets, batch and
# replay; TD3's own exploration, and one more critic update per step):
#   python train.py +experiment=reach_td3 reward=shaped
defaults:
  - override /agent: td3
  - override /reward: shaped  # the tube's report reward does not apply; reward=... still wins

lr: 1.0e-3  # Adam per optimizer step: the TD3 paper's
env:
  task: point  # bring the tip within goal_tolerance of a goal point (the lesson's task)
  control: torque  # the agents output joint torques (fractions of max_torque)
  obs: state  # joint angles rad, velocities rad/s, goal m: 7 numbers, no pixels
  max_steps: 100  # agent steps of 0.1 s: 10 s to reach, as reach_sac
agent:
  hidden_sizes: [64, 64]  # units per hidden layer, actor and each critic
  batch_size: 128  # transitions per update
  learning_starts: 1000  # agent steps of uniform random torques first (20-40 episodes)
  # Critic updates per agent step (the actor's every policy_delay-th): with 2, the last 100 of
  # 300 episodes reached 0.89 and 0.89 (seeds 0, 1); with 3, 0.92 and 0.93.
  updates_per_step: 3
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: 1/(1-0.98) = 50 steps (5 s) of effective horizon
  # Acting noise std (action units = fractions of max_torque): at the paper's 0.1 the last 100
  # reached 0.82 and 0.78 (2 updates per step), at 0.2 0.89 and 0.89; with 3 updates per step,
  # 0.92 and 0.93 at 0.2, and at 0.3 0.98, 0.91, 0.96, 0.95, 0.93 (seeds 0-4, median 0.95).
  exploration_noise: 0.3
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
