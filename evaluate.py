"""Evaluate a checkpoint: ``python evaluate.py checkpoint=<file or run dir> episodes=N``.

Prints a small table (mean, std, min, max of the game score, catch rate), writes
``eval_<checkpoint name>.json`` and a GIF next to the checkpoint's run (or to ``out=``).
Works for the checkpoints of every agent in ``orbcatch.registry`` (DQN, NFQ, tree FQI, SB3 DQN).
"""

import sys

import hydra
from omegaconf import DictConfig

from orbcatch.tools.errors import report
from orbcatch.tools.evaluate import evaluate_checkpoint


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> float:
    try:
        return evaluate_checkpoint(cfg)["return_mean"]
    except (Exception, KeyboardInterrupt) as err:
        sys.exit(report(err))


if __name__ == "__main__":
    main()
