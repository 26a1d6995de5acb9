# @package _global_
# Every quirk of the original agent on: the agent that produced the report's numbers. They are
# agent=dqn_original's defaults: lazy_head, late_transitions, bootstrap_terminal,
# bn_train_acting, lstm_greedy_only (with agent.use_lstm), scale_input=false (raw 0-255 pixels),
# and original_accuracy (the printout: cumulative, win = final reward >= REWARD_WIN).
defaults:
  - override /agent: dqn_original
