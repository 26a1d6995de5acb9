# @package _global_
# Every component but prioritized (the ablation's "one removed" row).
defaults:
  - all
  - _self_

agent:
  prioritized: false
