# @package _global_
# One quirk of the original agent on the fixed agent: agent.bn_train_acting.
defaults:
  - override /agent: dqn_original
agent:
  lazy_head: false
  late_transitions: false
  bootstrap_terminal: false
  bn_train_acting: true
  lstm_greedy_only: false
  scale_input: true
  original_accuracy: false
