# @package _global_
# The side camera and a top-down one over the annulus alone (centred on it at x = 0.85 m, the
# same height, a 38 degree field of view): the 2-D field's tube is 3 pixels wide in it, against
# 2 in the whole-floor top view (python -m docsgen.tube_pixels, in the repository).
env:
  camera2:
    eye: [0.85, 0.0, 3.6]
    target: [0.85, 0.0, 0.0]
    fov: 38.0
