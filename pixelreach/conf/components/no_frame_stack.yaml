# @package _global_
# Every component but frame_stack (the ablation's "one removed" row).
defaults:
  - all
  - _self_

agent:
  frame_stack: 1
