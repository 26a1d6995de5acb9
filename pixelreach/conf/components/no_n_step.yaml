# @package _global_
# Every component but n_step (the ablation's "one removed" row).
defaults:
  - all
  - _self_

agent:
  n_step: 1
