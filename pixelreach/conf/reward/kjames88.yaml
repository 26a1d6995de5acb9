# @package _global_
# kjames88's port: +K, -reward_loss, -50 / -25 for a wrong link (the gripper's middle / other),
# (2.5 - d^2) / 2.5 - [d grew] - 1 in between (env/reward_kjames88.py).
env:
  reward: kjames88
