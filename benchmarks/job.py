"""One benchmark job, run in its own process by ``benchmarks/agents.py`` (so its peak RSS is its own).

    python -m benchmarks.job OUT_JSON RUN_DIR override [override ...]

Trains with ``train(cfg)`` as ``train.py`` does, timing every evaluation so that the speed
figures are those of training alone (evaluation is the same protocol for every agent and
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
import time
from pathlib import Path

import numpy as np
import torch
from hydra import compose, initialize_config_dir
from omegaconf import open_dict

import orbcatch.experiment.run as run_module
from orbcatch import builders
from orbcatch.dqn.replay import bytes_needed
from orbcatch.training import train

CONF = Path(__file__).resolve().parents[1] / "conf"
EVAL_SECONDS: list[float] = []


def _timed_evaluate(original):
    def evaluate(self, *args, **kwargs):
        start = time.perf_counter()
        try:
            return original(self, *args, **kwargs)
        finally:
            EVAL_SECONDS.append(time.perf_counter() - start)
    return evaluate


def dqn_bytes_per_transition(cfg) -> float:
    env = builders.env_factory(cfg)()
    space = env.observation_space
    env.close()
    stack = int(cfg.preprocess.get("frame_stack", 1)) if len(space.shape) >= 3 else 1
    return bytes_needed(cfg.agent.buffer_size, space.shape, space.dtype, stack, cfg.agent.prioritized) / cfg.agent.buffer_size


def main(out_json: str, run_dir: str, overrides: list[str]) -> None:
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=overrides)
    with open_dict(cfg):
        cfg.run_dir = run_dir
    run_module.Run.evaluate = _timed_evaluate(run_module.Run.evaluate)  # instrumentation only
    train(cfg)
    result = json.loads((Path(run_dir) / "eval.json").read_text())
    if "updates" not in result:  # our DQN: its update counter is in the checkpoint
        state = torch.load(Path(run_dir) / "checkpoints" / "last.pt", weights_only=False)
        result["updates"] = int(state["agent"]["updates"])
    if result.get("replay_bytes_per_transition") is None:
        result["replay_bytes_per_transition"] = dqn_bytes_per_transition(cfg)
    evals = np.cumsum(EVAL_SECONDS)
    for entry, spent in zip(result["history"], evals):  # wall-clock of training alone at each eval
        entry["train_seconds"] = entry["wall_seconds"] - float(spent)
    result["eval_seconds"] = float(evals[-1]) if len(evals) else 0.0
    result["train_seconds"] = result["wall_seconds"] - result["eval_seconds"]
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: KiB
    result["overrides"] = list(overrides)
    Path(out_json).write_text(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
