# @package _global_
# A tiny CPU run for smoke tests: python train.py +experiment=debug
env:
  max_steps: 20
agent:
  replay_size: 500
train:
  episodes: 6
  checkpoint_every: 3
  video_episodes: 1
  progress: false
