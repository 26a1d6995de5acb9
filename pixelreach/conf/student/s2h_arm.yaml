# @package _global_
# S2H-Mobile's objective 1, as its writeup gives it: velocity control, RMSprop at 0.1, batch 32,
# an LSTM of 64, ε 0.7 -> 0.02, the template's reward at ±10 with 10 x the approach (α 0.9).
# Reported: 98.0 % after 100 episodes (the template's cumulative printout). The student ran the
# project template's agent, so its quirks are on.
#   python train.py +student=s2h_arm
defaults:
  - /quirks: all
  - override /objective: arm
  - override /reward: linear
lr: 0.1
env:
  control: velocity
  reward_k: 10.0
  reward_loss: 10.0
  reward_scale: 10.0
  reward_offset: 0.0
  reward_alpha: 0.9
agent:
  optimizer: RMSprop
  batch_size: 32
  replay_size: 10000
  use_lstm: true
  lstm_size: 64
  eps_start: 0.7
  eps_end: 0.02
  eps_decay: 200
  gamma: 0.9
train:
  episodes: 100
