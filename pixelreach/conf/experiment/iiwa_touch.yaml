# @package _global_
# The KUKA iiwa (env.robot=iiwa, 7 DoF: 14 discrete moves) touches the fixed tube with its
# gripper stand-in from the side camera's frames alone; the target is 90 % within 1,500
# episodes and 20 minutes:
#   python train.py +experiment=iiwa_touch
# The learner is +learner=adam_ddqn's, chosen against the DQN's defaults
# (docs/preset-choices.md).
defaults:
  - /learner: adam_ddqn
  - override /objective: gripper

env:
  robot: iiwa
  dof: 7
train:
  episodes: 1500
  max_minutes: 20
  eval_every: 100
  eval_episodes: 20
