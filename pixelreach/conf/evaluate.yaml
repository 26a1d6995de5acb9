# python evaluate.py checkpoint=<run dir or checkpoint.pt> [episodes=100] [sim_gap=true|<preset>]
# Results go to the run directory (eval_clean.json / eval_<preset>.json), never to a Hydra dir.
defaults:
  - evaluate_schema
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: disabled

checkpoint: ???
episodes: 100
seed: 0
sim_gap: false  # false | true (= default) | none | mild | default | harsh
video: false
render: none  # none | human
device: cpu

hydra:
  output_subdir: null  # no .hydra/ folder: evaluation writes only into the run it reads
  run:
    dir: .
  job:
    chdir: false
