# @package _global_
# The 2-D field from pixels with what the state oracle (+experiment=task_2d_oracle) learned
# with: its learner, every component, and a top view over the annulus alone.
#   python train.py +experiment=task_2d_tuned
defaults:
  - task_2d
  - /components: all
  - override /cameras: side_top_close

lr: 5.0e-4  # Adam per optimizer step
agent:
  optimizer: Adam
  batch_size: 8  # transitions per update: the report's (at 32 a 2-D run took about 3x the minutes)
  replay_size: 50000  # transitions: every step of a 1,500-episode run
  learning_starts: 1000  # agent steps before the first update
  target_update: 500  # updates between hard syncs of the target network
  double_dqn: true  # the online net picks the next action, the target net values it
  gamma: 0.95  # per agent step: a horizon of about 20 steps
  eps_decay: 5000  # agent steps: epsilon's time constant (about 100 episodes)
