# @package _global_
# lwohlhart's setting (the same for both tasks): position control (0.15 rad), 2 DoF, RMSprop at
# 0.05, batch 128, no LSTM, ε 0.9 -> 0.01, the template's reward with win +100, every loss -30,
# 20 x the approach - 0.1 per step (α 0.2). Reported: task 1 92.1 %, task 2 83.0 % (cumulative;
# the episode counts are not in the text). The template's agent: its quirks are on.
#   python train.py +student=lwohlhart_arm
defaults:
  - /quirks: all
  - override /objective: arm
  - override /reward: linear
lr: 0.05
env:
  control: position
  reward_k: 100.0
  reward_loss: 30.0
  reward_scale: 20.0
  reward_offset: -0.1
  reward_alpha: 0.2
agent:
  optimizer: RMSprop
  batch_size: 128
  replay_size: 10000
  use_lstm: false
  eps_start: 0.9
  eps_end: 0.01
  eps_decay: 200
  gamma: 0.9
train:
  episodes: 100
