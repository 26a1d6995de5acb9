# @package _global_
# The pixel DQN (the default): discrete position/velocity moves from 64x64 frames.
defaults:
  - /agent_schema@agent: dqn

lr: 0.01  # the report's LEARNING_RATE
