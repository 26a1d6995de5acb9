# @package _global_
# task_2d_tuned with a wrist camera in place of the top view: the side frame and one from a
# level camera carried above the gripper, where the tube's offset from the gripper is the
# offset from the image's centre.
#   python train.py +experiment=task_2d_wrist
defaults:
  - task_2d_tuned
  - override /cameras: side_wrist
