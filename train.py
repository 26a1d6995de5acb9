"""Train the pixel DQN: `python train.py lr=0.01 objective=gripper` (Hydra; see README)."""

import hydra
from omegaconf import DictConfig

from pixelreach.config import register
from pixelreach.launch import run_job

register()


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> float:
    return run_job(cfg)


if __name__ == "__main__":
    main()
