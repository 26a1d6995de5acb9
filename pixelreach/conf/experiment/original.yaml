# @package _global_
# The original agent, bugs and all, with the report's values (which are the defaults):
#   python train.py +experiment=original objective=gripper
defaults:
  - /quirks: all
