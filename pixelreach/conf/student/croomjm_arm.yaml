# @package _global_
# croomjm's setting (run 2): position control (0.15 rad), the tube drawn along x each episode
# (its plugin's model offset of 0.02-0.30 m: x in [1.17, 1.45]), RMSprop at 0.005, batch 16, an
# LSTM of 64, ε 0.9 -> 0.05 over 100 steps, and its reward: +50 for the gripper base's touch, +5
# for link2's (both end the episode as the arm's wins; other links' touches go on), -10 on the
# ground (the gripper's box at z <= 0), -1 at the timeout, the low-passed approach (α 0.3)
# between. Reported: 94.4 % of episodes touched with link2 or the gripper base, 87.5 % with the
# gripper base, after 785 episodes (cumulative). This preset's accuracy is the first: its wins
# are both links' touches. The template's agent: its quirks are on.
#   python train.py +student=croomjm_arm
defaults:
  - /quirks: all
  - override /objective: arm
  - override /reward: croomjm
lr: 0.005
env:
  control: position
  win_links: [link2, gripperbase]
  wrong_contact: ignore
  target_randomize: true
  target_x_range: [1.17, 1.45]
  ground_z: 0.0
  reward_k: 50.0
  reward_loss: 10.0
  reward_alpha: 0.3
agent:
  optimizer: RMSprop
  batch_size: 16
  replay_size: 10000
  use_lstm: true
  lstm_size: 64
  eps_start: 0.9
  eps_end: 0.05
  eps_decay: 100
  gamma: 0.9
train:
  episodes: 785
