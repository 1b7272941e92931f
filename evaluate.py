"""Evaluate a checkpoint: ``python evaluate.py checkpoint=<file or run dir> episodes=N``.

Prints a small table (mean, std, min, max of the game score, catch rate), writes
``eval_<checkpoint name>.json`` and a GIF next to the checkpoint's run (or to ``out=``).
Works for the checkpoints of every agent of this project (DQN, NFQ, SB3 DQN).
"""

import sys

import hydra
from omegaconf import DictConfig

from orbcatch.evaluate_checkpoint import evaluate_checkpoint
from orbcatch.training import USER_ERRORS


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> float:
    try:
        return evaluate_checkpoint(cfg)["return_mean"]
    except USER_ERRORS as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
