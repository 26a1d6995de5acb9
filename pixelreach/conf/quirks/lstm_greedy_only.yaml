# @package _global_
# One quirk of the original agent on the fixed agent: agent.lstm_greedy_only.
agent:
  lstm_greedy_only: true
