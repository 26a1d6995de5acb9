# @package _global_
# The side camera and one carried on the wrist: 0.7 m above the gripper's centre, level, looking
# straight down with the image's up along the arm. It turns with the base and sinks with the
# gripper, so the tube grows in it as the reach closes (python -m docsgen.tube_pixels, in the
# repository).
env:
  camera2:
    mount: gripper  # eye, target and up are offsets from the gripper, in the arm's heading
    eye: [0.0, 0.0, 0.7]
    target: [0.0, 0.0, -1.0]
    up: [1.0, 0.0, 0.0]
    fov: 60.0
