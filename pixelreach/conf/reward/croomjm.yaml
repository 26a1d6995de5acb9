# @package _global_
# croomjm's port: +K for the gripper base's touch, +5 for link2's, -reward_loss on the ground,
# -1 at the timeout, the low-passed approach in between (env/reward_croomjm.py).
env:
  reward: croomjm
