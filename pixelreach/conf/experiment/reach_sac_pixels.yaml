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
  # The goal drawn 0.08 m in radius (the tolerance stays 0.05 m) and a camera 1.75 m from the
  # arm's plane framing its reach: the sphere is 4-6 pixels wide in every held-out placement,
  # against 1-2 with the report's camera and the tolerance's radius (docs/agents.md).
  goal_marker_radius: 0.08
  camera:
    eye: [0.7, -1.75, 0.95]
    target: [0.7, 0.0, 0.95]
agent:
  frame_stack: 3  # frames: velocities show as motion between them
  # The shift and 3-step returns (DrQ-v2's) together: seeds 1 and 2 reached 0.68 and 0.76
  # held-out at 30 min with both, 0.32 and 0.36 without the shift, and seed 1 0.36 with the
  # shift alone (docs/agents.md has every arm and this preset's five seeds)
  augment_shift: 4  # pixels of random shift (DrQ's at 84 x 84)
  n_step: 3  # rewards summed before bootstrapping (agent steps)
  # Greedy episodes act with actor and encoder copies averaged over ~1,000 updates: on the same
  # training, the held-out reach swings less and stands higher than the online actor's
  # (docs/agents.md compares them seed by seed)
  policy_average: 0.001  # Polyak weight per update
  feature_dim: 50  # encoder outputs the actor and critics read
  # A ReLU trunk died (the same output for every frame) within 3,500 updates on the seeds
  # that never learned; a leaky one cannot (docs/agents.md)
  encoder_activation: leaky_relu
  hidden_sizes: [256, 256]  # units per hidden layer, actor and each critic
  # transitions per update: a 64 x 64 conv update of 32 stacks costs ~35 ms of one AVX2 core
  # (~45 ms with train.keep_heap=false, and 128 stacks ~170 ms then), so 32 is what 30 minutes
  # of CPU affords
  batch_size: 32
  learning_starts: 1000  # agent steps of uniform random torques first
  replay_size: 40000  # transitions: every step of a run (one 12 KiB uint8 frame each)
  gamma: 0.98  # per agent step, as reach_sac
train:
  # The target is a time: 30 minutes of training (about 1,300 episodes on one AVX2 core once
  # it reaches), or 2,000 episodes if they come first on a faster machine
  max_minutes: 30
  episodes: 2000
  checkpoint_every: 500  # a checkpoint holds the replay's frames: ~0.54 GB at 40,000 transitions
  eval_every: 50  # held-out greedy evaluations (episodes)
  eval_episodes: 25
  video_episodes: 0
