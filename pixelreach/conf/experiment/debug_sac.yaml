# @package _global_
# A tiny SAC run on the torque arm for smoke tests: python train.py +experiment=debug_sac
# (agent=td3 after it swaps the agent: the keys below are the two agents' shared ones).
defaults:
  - override /agent: sac

env:
  control: torque
  obs: state
  max_steps: 20
agent:
  replay_size: 500
  batch_size: 16
  hidden_sizes: [32, 32]
  learning_starts: 30
train:
  episodes: 6
  checkpoint_every: 3
  video_episodes: 1
  progress: false
