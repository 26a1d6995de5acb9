# @package _global_
# One quirk of the original agent on the fixed agent: agent.late_transitions.
agent:
  late_transitions: true
