# @package _global_
# The side camera and a top-down one (env.camera2.*: its eye, target, up and fov), their frames
# stacked as 6 channels: the top view shows the depth the side view cannot.
env:
  camera2: {}
