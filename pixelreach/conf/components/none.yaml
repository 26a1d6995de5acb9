# @package _global_
# The report's plain agent: no component on (the defaults).
agent:
  frame_stack: 1
  n_step: 1
  dueling: false
  augment_shift: 0
  prioritized: false
