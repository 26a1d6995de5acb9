# @package _global_
# SAC on the torque arm's point task from the camera alone, DrQ-style (a leaky-ReLU conv encoder
# trained by the critic, 3 frames stacked, random shifts of 4 pixels, 3-step returns), with an
# averaged policy for greedy episodes, for 30 minutes of training:
#   python train.py +experiment=reach_sac_pixels              (agent=td3: the same for TD3)
# Only keys both agents have, so agent=td3 swaps the learner and keeps the rest.
defaults:
  - override /agent: sac
  - override /reward: shaped  # -distance per step, as +experiment=reach_sac

lr: 1.0e-3  # Adam per optimizer step, as reach_sac
env:
  task: point
  control: torque  # joint torques, fractions of max_torque
  obs: pixels  # 64 x 64 RGB frames: the goal is seen, not given
  max_steps: 100  # agent steps of 0.1 s: 10 s to reach, as reach_sac
  # a sphere 4-6 pixels wide wherever it is drawn, against 1-2 with the report's camera and the
  # tolerance's radius (the tolerance stays 0.05 m; docs/agents.md)
  goal_marker_radius: 0.08
  camera:
    eye: [0.7, -1.75, 0.95]
    target: [0.7, 0.0, 0.95]
agent:
  frame_stack: 3  # frames: velocities show as motion between them
  # the shift and 3-step returns (DrQ-v2's) together: either alone learned less (docs/preset-choices.md)
  augment_shift: 4  # pixels of random shift (DrQ's at 84 x 84)
  n_step: 3  # rewards summed before bootstrapping (agent steps)
  # greedy episodes act with an actor and encoder averaged over ~1,000 updates: the held-out
  # reach swings less (docs/agents.md)
  policy_average: 0.001  # Polyak weight per update
  feature_dim: 50  # encoder outputs the actor and critics read
  # the trunk: leaky_relu by default; a ReLU one died on the failing seeds (docs/agents.md)
  hidden_sizes: [256, 256]  # units per hidden layer, actor and each critic
  # transitions per update: what 30 minutes of one core affords (docs/preset-choices.md)
  batch_size: 32
  learning_starts: 1000  # agent steps of uniform random torques first
  replay_size: 40000  # transitions: every step of a run (one 12 KiB uint8 frame each)
  gamma: 0.98  # per agent step, as reach_sac
train:
  # the target is a time: 30 minutes of training, or 2,000 episodes if they come first
  max_minutes: 30
  episodes: 2000
  checkpoint_every: 500  # a checkpoint holds the replay's frames: ~0.54 GB at 40,000 transitions
  eval_every: 50  # held-out greedy evaluations (episodes)
  eval_episodes: 25
  video_episodes: 0
