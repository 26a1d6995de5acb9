# @package _global_
# One quirk of the original agent on the fixed agent: raw 0-255 pixels (agent.scale_input=false).
defaults:
  - override /agent: dqn_original
agent:
  lazy_head: false
  late_transitions: false
  bootstrap_terminal: false
  bn_train_acting: false
  lstm_greedy_only: false
  scale_input: false
  original_accuracy: false
