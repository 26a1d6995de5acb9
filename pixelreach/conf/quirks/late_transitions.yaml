# @package _global_
# One quirk of the original agent on the fixed agent: agent.late_transitions.
defaults:
  - override /agent: dqn_original
agent:
  lazy_head: false
  late_transitions: true
  bootstrap_terminal: false
  bn_train_acting: false
  lstm_greedy_only: false
  scale_input: true
  original_accuracy: false
