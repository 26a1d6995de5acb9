# @package _global_
# Every component but dueling (the ablation's "one removed" row).
defaults:
  - all
  - _self_

agent:
  dueling: false
