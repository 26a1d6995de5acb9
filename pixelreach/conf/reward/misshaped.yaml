# @package _global_
# The lesson's mis-shaped reward: 6 x approach speed, which teaches overshoot.
env:
  reward: misshaped
