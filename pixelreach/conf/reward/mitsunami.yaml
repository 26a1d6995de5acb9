# @package _global_
# mitsunami's port: 100 K on a win, terms in the gripper's and the tube's x on the ground and
# in between, K (1 - tanh d) while approaching (env/reward_mitsunami.py).
env:
  reward: mitsunami
