# @package _global_
# TD3 on the torque arm's point task, beside +experiment=reach_sac (same env, nets, batch,
# replay and schedule; only TD3's own exploration differs):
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
  updates_per_step: 2  # critic updates per agent step (the actor's every policy_delay-th)
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: 1/(1-0.98) = 50 steps (5 s) of effective horizon
  # Acting noise std (action units = fractions of max_torque): at the paper's 0.1 the policy
  # found the goals late (0.32 of the last 100 episodes, seed 0); 0.2 reached 0.61.
  exploration_noise: 0.2
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
