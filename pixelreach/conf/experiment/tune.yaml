# @package _global_
# A hyperparameter search over what the report tuned, through Hydra's Optuna sweeper (needs:
# pip install -e .[tune]). One override picks the search:
#   python train.py -m +experiment=tune hydra/sweeper/sampler=pso     # particle swarm (nevergrad)
#   python train.py -m +experiment=tune hydra/sweeper/sampler=cmaes   # CMA-ES (Optuna's)
#   python train.py -m +experiment=tune                               # TPE (Optuna's, the default)
# Each trial trains train.repeats seeds, seed..seed+repeats-1 = 1000-1002, and scores their mean
# last-100 accuracy: search seeds from 1000 on, so that none is one of the evaluation seeds
# 0-4 on which a searched configuration is then re-run. Optuna writes the best trial to
# <sweep dir>/optimization_results.yaml and logs it; pixelreach-study reads the trials.
defaults:
  - override /objective: gripper
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

seed: 1000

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
    n_trials: 48
    n_jobs: 2
    max_failure_rate: 1.0  # a failed trial (a diverged run, a stopped one) is one bad point
    sampler:
      seed: 0
    # The report's Table 2 keys, each over the span the report and the ports that met the
    # rubric used: lr over the report's three rates (0.1 to 0.001), the rest around Table 2.
    params:
      lr: tag(log, interval(0.001, 0.1))
      agent.gamma: interval(0.8, 0.999)
      agent.eps_start: interval(0.5, 1.0)
      agent.eps_end: interval(0.01, 0.1)
      agent.eps_decay: int(interval(50, 1000))
      agent.batch_size: choice(8, 16, 32, 64, 128)
      agent.use_lstm: choice(false, true)
      agent.lstm_size: choice(32, 64, 128, 256)
      env.reward_alpha: interval(0.1, 0.9)
      env.reward_beta: interval(0.5, 8.0)
