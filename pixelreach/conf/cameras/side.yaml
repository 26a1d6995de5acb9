# @package _global_
# The report's one side camera: 3-channel frames.
env:
  camera2: null
