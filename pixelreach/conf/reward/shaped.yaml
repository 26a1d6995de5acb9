# @package _global_
# The lesson's shaped reward: -distance every step.
env:
  reward: shaped
