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
  # critic updates per agent step (the actor's every policy_delay-th): 3 learned faster than 2
  # (docs/preset-choices.md has the runs behind each choice of this preset)
  updates_per_step: 3
  replay_size: 100000  # transitions: every step of a 300-episode run
  gamma: 0.98  # per agent step: 1/(1-0.98) = 50 steps (5 s) of effective horizon
  # acting noise std (action units = fractions of max_torque): more than the paper's 0.1,
  # which explored too little to reach in 300 episodes
  exploration_noise: 0.3
train:
  episodes: 300
  checkpoint_every: 300
  video_episodes: 0
