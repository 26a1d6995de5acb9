# @package _global_
# The report's suggestion of a swarm-style search, with Optuna (needs: pip install -e .[tune]).
#   python train.py -m +experiment=tune
# Each trial trains train.repeats seeds and scores their mean last-100 accuracy; Optuna writes
# the best trial to <sweep dir>/optimization_results.yaml and logs it.
defaults:
  - override /objective: gripper
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

train:
  episodes: 200
  repeats: 3
  video_episodes: 0

hydra:
  sweep:
    subdir: ${hydra.job.num}  # trial values are long floats: keep the names short
  sweeper:
    direction: maximize
    study_name: pixelreach_tune
    n_trials: 20
    n_jobs: 2
    sampler:
      seed: 0
    params:
      lr: tag(log, interval(0.0005, 0.1))
      agent.gamma: interval(0.8, 0.99)
      agent.eps_decay: int(interval(50, 1000))
      env.reward_alpha: interval(0.1, 0.9)
      env.reward_beta: interval(0.5, 8.0)
