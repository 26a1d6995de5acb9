# @package _global_
# The fixed agent: every quirk of the original off (the defaults).
agent:
  lazy_head: false
  late_transitions: false
  bootstrap_terminal: false
  bn_train_acting: false
  scale_input: true
  lstm_greedy_only: false
train:
  original_accuracy: false
