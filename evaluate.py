"""Evaluate a trained run greedily: `python evaluate.py checkpoint=<run dir> episodes=100
sim_gap=true video=true` (Hydra; conf/evaluate.yaml; see pixelreach/evaluate.py)."""

import hydra
from omegaconf import DictConfig

from pixelreach.evaluate import cli, register

register()


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    cli(cfg)


if __name__ == "__main__":
    main()
