# @package _global_
# TD3 on the torque arm's state vector: agent=td3 env.control=torque env.obs=state
defaults:
  - /agent_schema@agent: td3
