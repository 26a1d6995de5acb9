# @package _global_
# Objective 2: only the gripper base touches the tube (rubric: 80 %).
env:
  objective: gripper
