# pixelreach: `python train.py` with these defaults; any key is an override (see README).
# Groups later in the list override earlier ones; +experiment=... comes last of all.
# The agent group comes before _self_, which ties agent.lr to the one top-level lr.
defaults:
  - schema
  - agent: dqn  # any registered agent (python train.py --help lists them)
  - _self_
  - objective: arm
  - reward: report
  - cameras: side  # side | side_top (conf/cameras)
  - override hydra/launcher: cores  # joblib, one job per core; or submitit_slurm, ray, ...
  - override hydra/help: train  # what the app does, examples, the presets (conf/hydra/help)

lr: ${agent_default:lr}  # the chosen agent's own default (its config dataclass), unless set

agent:
  lr: ${lr}  # one key: set lr (validation refuses an agent.lr that differs)
env:
  gamma: ${agent.gamma}  # the potential-based shaping discounts with the agent's gamma

hydra:
  run:
    # a resumed run (train.resume=...) continues in its own directory; a new one gets a
    # directory of its own (time to the microsecond and the process id)
    dir: ${run_dir:${train.resume},outputs/runs/${stamp:}}
  # a resume keeps the run's .hydra/ as it started (each resume is appended to .hydra/resumes.log)
  output_subdir: ${output_subdir:${train.resume}}
  callbacks:
    sweep:  # a failed or stopped job makes the sweep's exit status non-zero, with one line
      _target_: pixelreach.training.sweep.SweepEnd
  sweep:
    dir: outputs/multirun/${stamp:}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  job:
    name: train  # the log file is train.log whichever entry point started the app
    chdir: false
    config:
      override_dirname:
        exclude_keys: [train.resume, train.progress, hydra/launcher, device]
