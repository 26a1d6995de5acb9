"""The command-line apps: Hydra entry points over the configs shipped in pixelreach/conf.

Installed as console scripts (``pixelreach-train``, ``pixelreach-evaluate``), reachable as
``python -m pixelreach train|evaluate ...``, and wrapped by the repository's train.py and
evaluate.py. The configs live inside the package, so an installed wheel runs from any directory.
"""

from __future__ import annotations

import sys

import hydra
from omegaconf import DictConfig

from pixelreach.training import agents, config, evaluate, launch

CONFIGS = "pkg://pixelreach.conf"


@hydra.main(version_base="1.3", config_path=CONFIGS, config_name="config")
def _train(cfg: DictConfig) -> float:
    return launch.run_job(cfg)


@hydra.main(version_base="1.3", config_path=CONFIGS, config_name="evaluate")
def _evaluate(cfg: DictConfig) -> None:
    evaluate.cli(cfg)


def train() -> None:
    """``pixelreach-train [overrides]``: train (``-m`` sweeps), the report's values by default."""
    bad = agents.bad_agent_choice(sys.argv[1:])
    if bad:  # Hydra's own message for an unknown group option spans several lines
        print(f"error: bad config: {bad}", file=sys.stderr)
        sys.exit(2)
    config.register()
    _train()


def evaluate_main() -> None:
    """``pixelreach-evaluate checkpoint=<run dir> [episodes=100] [sim_gap=true]``."""
    evaluate.register()
    _evaluate()
