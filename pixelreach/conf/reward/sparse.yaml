# @package _global_
# The lesson's sparse reward: 1 on a win, 0 otherwise.
env:
  reward: sparse
