# @package _global_
# S2H-Mobile's objective 2: position control (0.15 rad), Adam at 0.1, batch 256, an LSTM of 256,
# ε 0.7 -> 0.02, the template's reward at ±20 with 4 x the approach - 0.3 per step (α 0.4).
# Reported: 82.0 % after 228 episodes (cumulative). The template's agent: its quirks are on.
# Batch 256 costs ~30x the report's update: hours on a laptop CPU.
#   python train.py +student=s2h_gripper
defaults:
  - /quirks: all
  - override /objective: gripper
  - override /reward: linear
lr: 0.1
env:
  control: position
  reward_k: 20.0
  reward_loss: 20.0
  reward_scale: 4.0
  reward_offset: -0.3
  reward_alpha: 0.4
agent:
  optimizer: Adam
  batch_size: 256
  replay_size: 10000
  use_lstm: true
  lstm_size: 256
  eps_start: 0.7
  eps_end: 0.02
  eps_decay: 200
  gamma: 0.9
train:
  episodes: 228
