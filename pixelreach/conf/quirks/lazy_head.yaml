# @package _global_
# One quirk of the original agent on the fixed agent: agent.lazy_head.
agent:
  lazy_head: true
