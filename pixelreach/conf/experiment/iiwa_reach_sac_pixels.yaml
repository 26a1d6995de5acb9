# @package _global_
# SAC on the KUKA iiwa's point task from the camera alone: 7 joint torques, the goal a drawn
# sphere in the robot's reach, the encoder and settings of +experiment=reach_sac_pixels, with
# the iiwa's own side framing; the target is 90 % held-out within 60 minutes of training:
#   python train.py +experiment=iiwa_reach_sac_pixels
defaults:
  - reach_sac_pixels

env:
  robot: iiwa
  dof: 7
  camera:  # the iiwa's side framing (sim/robots/iiwa.py), which reach_sac_pixels' pose replaces
    eye: [0.35, -1.7, 0.7]
    target: [0.35, 0.0, 0.7]
train:
  max_minutes: 60
  episodes: 6000
