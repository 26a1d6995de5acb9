# @package _global_
# Every quirk of the original agent on: the agent that produced the report's numbers.
agent:
  lazy_head: true          # head (and LSTM) built after the optimizer: never trained
  late_transitions: true   # (s_t-1, a_t, s_t, r_t) from the 3rd step; terminal stored twice
  bootstrap_terminal: true # no terminal masking
  bn_train_acting: true    # BatchNorm on batch statistics of one frame when acting
  scale_input: false       # raw 0-255 pixels
  lstm_greedy_only: true   # LSTM state moved on greedy steps only (with agent.use_lstm)
train:
  original_accuracy: true  # the printout: cumulative, win = final reward >= REWARD_WIN
