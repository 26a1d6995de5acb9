# @package _global_
# The fixed agent: agent=dqn, which has none of the original's quirks.
defaults:
  - override /agent: dqn
