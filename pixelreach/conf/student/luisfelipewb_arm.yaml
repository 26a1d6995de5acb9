# @package _global_
# luisfelipewb's objective 1: position control at 0.05 rad, RMSprop at 0.1, batch 32, a replay
# of 20000, an LSTM of 256, and its reward (env/reward_luisfelipewb.py): win +100, loss -50,
# timeout -10, +1 / -2 on the sign of the low-passed approach (α 0.05). ε is the template's
# (0.9 -> 0.05 over 200 steps; its report names no other). Reported: over 99 % after 100
# episodes (cumulative). The template's agent: its quirks are on.
#   python train.py +student=luisfelipewb_arm
defaults:
  - /quirks: all
  - override /objective: arm
  - override /reward: luisfelipewb
lr: 0.1
env:
  control: position
  joint_delta: 0.05
  reward_k: 100.0
  reward_loss: 50.0
  reward_alpha: 0.05
agent:
  optimizer: RMSprop
  batch_size: 32
  replay_size: 20000
  use_lstm: true
  lstm_size: 256
  eps_start: 0.9
  eps_end: 0.05
  eps_decay: 200
  gamma: 0.9
train:
  episodes: 100
