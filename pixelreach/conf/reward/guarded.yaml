# @package _global_
# Shaped approach, a step cost, and a crash penalty larger than any timeout's cost (a crash is
# never the cheaper return; env/reward_guarded.py states and proves the bound).
env:
  reward: guarded
