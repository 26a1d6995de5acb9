# @package _global_
# SAC touching the tube with the gripper, under torque control, from the camera alone, with
# the pixel learner of +experiment=reach_sac_pixels (its leaky trunk, the default, and its
# averaged policy) less its random shift and n-step returns:
#   python train.py +experiment=touch_sac_pixels              (agent=td3: the same for TD3)
# The report's task, tube and reward; only the control and the learner differ.
defaults:
  - override /agent: sac
  - override /objective: gripper

lr: 1.0e-3
env:
  control: torque  # joint torques, fractions of max_torque
  obs: pixels  # the report's 64 x 64 side camera
agent:
  frame_stack: 3
  # no random shift: the tube and the camera never move, so exact pixel positions are the
  # signal (docs/preset-choices.md)
  augment_shift: 0
  # greedy episodes act with an averaged actor and encoder, as reach_sac_pixels (its five
  # seeds: docs/agents.md)
  policy_average: 0.001  # Polyak weight per update
  feature_dim: 50
  hidden_sizes: [256, 256]
  batch_size: 32  # as reach_sac_pixels: what 30 minutes of CPU affords
  learning_starts: 1000
  replay_size: 40000
  gamma: 0.98
train:
  # episodes end early on a wrong link's contact: 1,200 are ~18,000-19,000 agent steps
  episodes: 1200
  checkpoint_every: 1200
  eval_every: 100  # the report's tube is fixed: each evaluation reads 0 or 1
  eval_episodes: 25
  video_episodes: 0
