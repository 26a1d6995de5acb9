site_name: pixelreach
site_description: A PyBullet arm that learns to reach from 64 x 64 camera frames, with a DQN (and SAC and TD3 on torques).
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
  palette:
    - scheme: default
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            show_source: false
            docstring_style: google
            show_root_heading: true
            heading_level: 3
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tasks and rewards: tasks-and-rewards.md
  - Robots: robots.md
  - Agents: agents.md
  - Configuration:
      - Overrides and presets: configuration.md
      - Reference: config-reference.md
      - How the presets were chosen: preset-choices.md
  - Sweeps and clusters: sweeps.md
  - TensorBoard and videos: tensorboard.md
  - Checkpoints, resume and bad input: checkpoints.md
  - Extending: extending.md
  - Results:
      - The report's claims, and each fix's worth: results-report.md
      - The reproduction, generated: reproduction.md
      - The learning-rate study: lr_study.md
      - The report's search, particle swarm: results-search.md
      - Harder tasks, held-out: results-heldout.md
      - The 2-D field: task2d.md
      - The 2-D field, the report's cameras and components: task2d-components.md
      - SAC and TD3 from pixels: results-sac-pixels.md
      - The lesson: lesson-guide.md
      - The lesson, measured: lesson.md
      - Reward modes: reward_modes.md
  - Benchmarks: benchmarks.md
  - The original and the report: original.md
  - How it is built:
      - Architecture: architecture.md
      - The port, in detail: how-it-is-built.md
  - Contributing: contributing.md
  - History:
      - SAC from pixels, how the presets got here: history-sac-pixels.md
      - The 2-D field's first pixel runs: history-2d.md
      - Earlier measurements: history.md
  - API: api.md
