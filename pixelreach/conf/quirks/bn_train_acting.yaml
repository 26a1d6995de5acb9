# @package _global_
# One quirk of the original agent on the fixed agent: agent.bn_train_acting.
agent:
  bn_train_acting: true
