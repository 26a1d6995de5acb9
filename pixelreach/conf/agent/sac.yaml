# @package _global_
# SAC on the torque arm's state vector: agent=sac env.control=torque env.obs=state
defaults:
  - /agent_schema@agent: sac

lr: 3.0e-4  # Adam, the SAC paper's
