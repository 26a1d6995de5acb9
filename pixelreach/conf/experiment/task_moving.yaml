# @package _global_
# A moving target: the tube slides along x in [0.9, 1.3] m at 0.1 m/s, turning at the ends,
# objective arm. One frame cannot show its velocity: train with frame stacking
# (+components=all) or agent.use_lstm=true.
#   python train.py +experiment=task_moving +components=all
env:
  target_randomize: true
  target_x_range: [0.9, 1.3]
  target_speed: 0.1
train:
  episodes: 600
  eval_every: 50
  eval_episodes: 20
