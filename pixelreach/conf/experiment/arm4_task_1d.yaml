# @package _global_
# The 4-DoF arm (env.robot=udacity4: the base unlocked and a wrist pitch) on the original's
# optional challenge: the tube's x drawn per episode in [0.9, 1.3] m, objective gripper, judged
# on 20 held-out placements spanning the range; the target is 90 % held-out within 1,000
# episodes and 15 minutes:
#   python train.py +experiment=arm4_task_1d               (+ train.curriculum=true)
defaults:
  - override /objective: gripper

env:
  robot: udacity4
  dof: 4  # 8 discrete moves: base, joint1, joint2, wrist
  target_randomize: true
  target_x_range: [0.9, 1.3]
train:
  episodes: 1000
  max_minutes: 15
  eval_every: 50
  eval_episodes: 20
