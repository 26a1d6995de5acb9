# @package _global_
# One quirk of the original agent on the fixed agent: raw 0-255 pixels.
agent:
  scale_input: false
