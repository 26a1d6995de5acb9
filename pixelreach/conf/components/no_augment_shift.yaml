# @package _global_
# Every component but augment_shift (the ablation's "one removed" row).
defaults:
  - all
  - _self_

agent:
  augment_shift: 0
