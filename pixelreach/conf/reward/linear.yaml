# @package _global_
# The project template's: +K on a win, -reward_loss (or -K) on any loss, timeout included, and
# reward_scale x (low-passed approach, metres per step) + reward_offset in between. The student
# ports of the project tuned this one.
env:
  reward: linear
