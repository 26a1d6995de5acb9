# @package _global_
# The report's: win K(2 - t/t_max), losses -K / -2K, exponential approach reward (Table 1).
env:
  reward: report
