# @package _global_
# The pixel DQN (the default): discrete position/velocity moves from 64x64 frames.
defaults:
  - /agent_schema@agent: dqn
