# @package _global_
# The original's optional challenge: the tube's x drawn per episode in [0.9, 1.3] m, objective
# gripper, judged on a held-out set of 20 placements spanning the range:
#   python train.py +experiment=task_1d [+components=all]
defaults:
  - override /objective: gripper

env:
  target_randomize: true
  target_x_range: [0.9, 1.3]
train:
  episodes: 300
  eval_every: 25
  eval_episodes: 20
