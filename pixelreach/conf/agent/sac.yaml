# @package _global_
# SAC on the torque arm's state vector: agent=sac env.control=torque env.obs=state
defaults:
  - /agent_schema@agent: sac
