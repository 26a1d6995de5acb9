# @package _global_
# What each fix of the original agent is worth: the original agent, each quirk alone on the
# fixed agent, and the fixed agent, on both objectives, 5 seeds, 200 episodes.
#   python train.py -m +experiment=quirks      then      pixelreach-study latest
train:
  episodes: 200
  video_episodes: 0

hydra:
  sweeper:
    params:
      +quirks: all,lazy_head,late_transitions,bootstrap_terminal,bn_train_acting,raw_input,none
      objective: arm,gripper
      seed: 0,1,2,3,4
