# @package _global_
# The state oracle of +experiment=iiwa_reach_sac_pixels: the same SAC, torques, goals and
# held-out evaluation, reading the state instead of frames, to tell seeing from acting:
#   python train.py +experiment=iiwa_reach_sac_oracle
defaults:
  - iiwa_reach_sac_pixels

env:
  obs: state  # joint angles rad, velocities rad/s, the goal m, and its offset m
  state_offset: true  # the goal minus the tip: the vector the reach must close
agent:
  frame_stack: 1  # the state holds the velocities a stack of frames would show
  augment_shift: 0  # pixels: no frames to shift
