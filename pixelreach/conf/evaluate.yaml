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
      ${called_as:evaluate} plays a trained run's policy greedily (no exploration, nothing
      learned) on the arm it trained on, or on a perturbed one (sim_gap=true), and writes
      eval_<tag>.json, and with video=true an mp4, beside the run's checkpoint.

      == Examples ==
        ${called_as:evaluate} checkpoint=<run dir>                      100 episodes, clean arm
        ${called_as:evaluate} checkpoint=<run dir> episodes=10 video=true   shortened, an mp4
        ${called_as:evaluate} checkpoint=<run dir> sim_gap=harsh        the sim-to-real stand-in
        ${called_as:evaluate} checkpoint=<run dir> placements=heldout   the run's held-out set

      == Keys (docs/config-reference.md explains each) ==

      $CONFIG
