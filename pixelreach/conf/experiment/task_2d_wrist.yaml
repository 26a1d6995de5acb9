# @package _global_
# task_2d_tuned with a wrist camera in place of the top view: the side frame and one from a
# level camera carried above the gripper, where the tube's offset from the gripper is the
# offset from the image's centre.
#   python train.py +experiment=task_2d_wrist
defaults:
  - task_2d_tuned
  - override /cameras: side_wrist

agent:
  # Held-out episodes are played by weights averaged over ~500 updates (with BatchNorm
  # statistics of their own), which swing less than the online ones; training never reads
  # them (docs/task2d.md, docs/preset-choices.md).
  policy_average: 0.002  # Polyak weight per update
