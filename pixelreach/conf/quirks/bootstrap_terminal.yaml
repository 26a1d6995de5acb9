# @package _global_
# One quirk of the original agent on the fixed agent: agent.bootstrap_terminal.
agent:
  bootstrap_terminal: true
