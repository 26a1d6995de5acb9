# @package _global_
# mitsunami's objective 2: position control at 0.10 rad, RMSprop at 0.1, batch 32, an LSTM of
# 32, ε 0.9 -> 0.05, and its reward (env/reward_mitsunami.py) with WIN 100, LOSS -100, α 0.9,
# the ground at 0.01 m. Its plugin counted a touch of the gripper's base or of its middle as the
# win. Reported: 82 % (84 of 102 episodes, cumulative). The template's agent: its quirks are on.
#   python train.py +student=mitsunami_gripper
defaults:
  - /quirks: all
  - override /objective: gripper
  - override /reward: mitsunami
lr: 0.1
env:
  control: position
  joint_delta: 0.10
  win_links: [gripperbase, gripper_middle]
  ground_z: 0.01
  reward_k: 100.0
  reward_loss: 100.0
  reward_alpha: 0.9
agent:
  optimizer: RMSprop
  batch_size: 32
  replay_size: 10000
  use_lstm: true
  lstm_size: 32
  eps_start: 0.9
  eps_end: 0.05
  eps_decay: 200
  gamma: 0.9
train:
  episodes: 102
