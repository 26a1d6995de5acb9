# @package _global_
# The report's Table 3: objective 2, lr in {0.1, 0.01, 0.001}, 5 trials of 100 runs each.
#   python train.py -m +experiment=lr_study      then      pixelreach-study latest
defaults:
  - override /objective: gripper

train:
  episodes: 100
  video_episodes: 0

hydra:
  sweeper:
    params:
      lr: 0.1,0.01,0.001
      seed: 0,1,2,3,4
