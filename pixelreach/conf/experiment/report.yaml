# @package _global_
# The report's exact values (section 3.b and Table 1): python train.py +experiment=report
lr: 0.01
env:
  camera: {width: 64, height: 64}
  reward_k: 10.0
  reward_alpha: null   # null = Table 1 for the chosen objective
  reward_epsilon: null
  reward_alpha1: null
  reward_beta: null
agent:
  optimizer: RMSprop
  replay_size: 10000
  batch_size: 8
  gamma: 0.9
  eps_start: 0.9
  eps_end: 0.05
  eps_decay: 200
  use_lstm: false
  lstm_size: 32
  grad_clip: value
  grad_clip_value: 1.0
  target_update: 0
  double_dqn: false
