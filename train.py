"""Train an agent: ``python train.py [group=option ...] [key=value ...]``.

    python train.py                                  # DQN on OrbCatch level 1 from pixels
    python train.py experiment=cartpole_dqn          # DQN on CartPole-v1 (MLP, tuned defaults)
    python train.py env=level3 model=nature_cnn reward=distance agent.lr=1e-4
    python train.py resume=outputs/2026-12-14/10-00-00_dqn_level1   # continue a run
    python train.py -m reward=sparse,potential seed=0,1,2           # a sweep (joblib)

A thin ``@hydra.main`` over ``orbcatch.training.train(cfg)``; see conf/config.yaml.
"""

import sys

import hydra
from omegaconf import DictConfig

from orbcatch.tools.errors import report
from orbcatch.training import in_multirun, train


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> float:
    try:
        return train(cfg)
    except (Exception, KeyboardInterrupt) as err:
        if in_multirun():  # let the launcher record this job as failed; the others go on
            raise
        sys.exit(report(err))


if __name__ == "__main__":
    main()
