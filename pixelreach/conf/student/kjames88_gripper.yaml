# @package _global_
# kjames88's task 2: position control at 0.05 rad, episodes of up to 200 steps, Adam at 0.001,
# batch 32, no LSTM, ε 0.9 -> 0.05, γ 0.999, and its reward (env/reward_kjames88.py): ±100,
# -50 / -25 for the gripper's middle / another wrong link, (2.5 - d^2) / 2.5 - [d grew] - 1
# between. Reported: 88 % (88 of 100 episodes, cumulative). The template's agent: its quirks
# are on.
#   python train.py +student=kjames88_gripper
defaults:
  - /quirks: all
  - override /objective: gripper
  - override /reward: kjames88
lr: 0.001
env:
  control: position
  joint_delta: 0.05
  max_steps: 200
  reward_k: 100.0
  reward_loss: 100.0
agent:
  optimizer: Adam
  batch_size: 32
  replay_size: 10000
  use_lstm: false
  eps_start: 0.9
  eps_end: 0.05
  eps_decay: 200
  gamma: 0.999
train:
  episodes: 100
