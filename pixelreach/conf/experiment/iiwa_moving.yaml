# @package _global_
# The KUKA iiwa (7 DoF) and the moving target: the tube slides along x in the robot's range
# (0.5-0.8 m) at 0.1 m/s, turning at the ends, objective arm. One frame cannot show its
# velocity, so 3 frames are stacked. The target is 85 % held-out within 3,000 episodes:
#   python train.py +experiment=iiwa_moving               (+ train.curriculum=true)
env:
  robot: iiwa
  dof: 7
  target_randomize: true
  target_speed: 0.1
agent:
  frame_stack: 3
train:
  episodes: 3000
  eval_every: 100
  eval_episodes: 20
