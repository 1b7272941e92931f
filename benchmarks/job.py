"""One benchmark job, run in its own process by ``benchmarks/agents.py`` (so its peak RSS is its own).

    python -m benchmarks.job OUT_JSON RUN_DIR override [override ...]

Trains with ``train(cfg)`` as ``train.py`` does; the run records the seconds of every evaluation
(``eval_seconds``, ``train_seconds`` in eval.json), so that the speed figures are those of training alone (evaluation is the same protocol for every agent and
would only dilute the ratios), and writes ``OUT_JSON``: the run's ``eval.json`` plus
``peak_rss_mb``, ``eval_seconds``, ``train_seconds``, ``updates`` and
``replay_bytes_per_transition``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import json
import resource
import sys
from pathlib import Path

from omegaconf import open_dict

from orbcatch.config.build import env_factory
from orbcatch.config.compose import compose_config
from orbcatch.dqn.replay import bytes_needed
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.training import train


def dqn_bytes_per_transition(cfg) -> float:
    env = env_factory(cfg)()
    space = env.observation_space
    env.close()
    stack = int(cfg.preprocess.get("frame_stack", 1)) if len(space.shape) >= 3 else 1
    return bytes_needed(cfg.agent.buffer_size, space.shape, space.dtype, stack, cfg.agent.prioritized) / cfg.agent.buffer_size


def main(out_json: str, run_dir: str, overrides: list[str]) -> None:
    cfg = compose_config(overrides)
    with open_dict(cfg):
        cfg.run_dir = run_dir
    train(cfg)
    result = json.loads((Path(run_dir) / "eval.json").read_text())
    if "updates" not in result:  # our DQN: its update counter is in the checkpoint
        result["updates"] = int(load_checkpoint(run_dir)["agent"]["updates"])
    if result.get("replay_bytes_per_transition") is None:
        result["replay_bytes_per_transition"] = dqn_bytes_per_transition(cfg)
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: KiB
    result["overrides"] = list(overrides)
    Path(out_json).write_text(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
