# @package _global_
# The iiwa's state oracle: +experiment=iiwa_touch with the DQN reading the state instead of
# frames, to tell seeing from acting, with the learner the 2-D field's oracle used:
#   python train.py +experiment=iiwa_touch_oracle
defaults:
  - iiwa_touch

lr: 1.0e-3  # Adam per optimizer step
env:
  obs: state  # joint angles rad, velocities rad/s, the tube's centre m, and its offset m
  state_offset: true  # the tube's centre minus the gripper's: the vector the reach must close
agent:
  optimizer: Adam
  hidden_sizes: [256, 256]  # units per hidden layer of the MLP
  batch_size: 64  # transitions per update
  replay_size: 100000  # transitions: every step of a 1,500-episode run
  learning_starts: 1000  # agent steps before the first update
  target_update: 500  # updates between hard syncs of the target network
  double_dqn: true  # the online net picks the next action, the target net values it
  gamma: 0.95  # per agent step: a horizon of about 20 steps
  eps_decay: 5000  # agent steps: epsilon's time constant
