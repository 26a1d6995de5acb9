# @package _global_
# luisfelipewb's port (objective 1): +K, -reward_loss, -10 at the timeout, +1 / -2 on the sign
# of the low-passed approach (env/reward_luisfelipewb.py).
env:
  reward: luisfelipewb
