# @package _global_
# TD3 on the torque arm's state vector: agent=td3 env.control=torque env.obs=state
defaults:
  - /agent_schema@agent: td3

lr: 3.0e-4  # Adam, the TD3 authors' code's
