# Particle swarm optimisation (the report's suggestion): nevergrad's PSO through its ask/tell
# interface, as a sampler of Hydra's Optuna sweeper (pixelreach/training/pso.py; needs
# pip install -e .[tune]). The swarm searches hydra.sweeper.params; popsize particles, each
# trial one particle's position, n_jobs of them evaluated at a time.
#   python train.py -m +experiment=tune hydra/sweeper/sampler=pso
_target_: pixelreach.training.pso.PSOSampler
seed: null
popsize: 8
search_space: ${hydra.sweeper.params}
budget: ${hydra.sweeper.n_trials}
num_workers: ${hydra.sweeper.n_jobs}
