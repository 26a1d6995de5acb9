# The default multirun launcher: joblib processes, one job per core (joblib's own default is 10).
defaults:
  - joblib

n_jobs: -1
