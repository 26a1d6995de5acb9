# @package _global_
# The original's accuracy printout as the headline: cumulative, win = final reward >= K,
# on the fixed agent.
defaults:
  - override /agent: dqn_original
agent:
  lazy_head: false
  late_transitions: false
  bootstrap_terminal: false
  bn_train_acting: false
  lstm_greedy_only: false
  scale_input: true
  original_accuracy: true
