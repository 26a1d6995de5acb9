# python evaluate.py checkpoint=<run dir or checkpoint.pt> [episodes=100] [sim_gap=true|<preset>]
# Results go to the run directory (eval_clean.json / eval_<preset>.json), never to a Hydra dir.
# Every key and its default is evaluate's schema (EvalConfig, training/evaluate.py).
defaults:
  - evaluate_schema
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: disabled

hydra:
  output_subdir: null  # no .hydra/ folder: evaluation writes only into the run it reads
  run:
    dir: .
  job:
    chdir: false
  help:  # evaluate's own keys: train's groups do not apply here
    template: |-
      evaluate: play a trained run's policy and write eval_<tag>.json beside its checkpoint.

      python evaluate.py checkpoint=<run dir> [key=value ...]

      == Keys (docs/config-reference.md explains each) ==

      $CONFIG
