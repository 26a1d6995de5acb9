# @package _global_
# The report's "2D field" with 3 DoF: the tube anywhere in an annulus around the base (radius
# 0.9-1.3 m, +-1.0 rad about +x), the base joint unlocked and widened to +-1.2 rad, a top-down
# camera stacked with the side one (6 channels), objective gripper:
#   python train.py +experiment=task_2d +components=all     (side camera only: cameras=side)
defaults:
  - override /objective: gripper
  - override /cameras: side_top

env:
  dof: 3
  target_placement: annulus
  target_radius_range: [0.9, 1.3]
  target_angle_range: [-1.0, 1.0]
  base_limit: 1.2
train:
  episodes: 1500
  eval_every: 50
  eval_episodes: 25
