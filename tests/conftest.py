"""Shared test set-up: headless pygame and matplotlib, and the fixtures every test module may use.

* ``compose_cfg(overrides, run_dir=None)`` -- the project's Hydra config (``orbcatch.config.compose``),
  with ``run_dir`` set when given (``train(cfg)`` then writes there);
* ``tiny_cartpole`` -- overrides for a 600-step run of the tuned CartPole DQN (``experiment=cartpole_dqn``)
  with evaluations and checkpoints at steps 300 and 600: seconds on one thread.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest
from omegaconf import DictConfig, open_dict

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

from orbcatch.config.compose import compose_config  # noqa: E402 (after the environment above)

TINY_CARTPOLE = ("experiment=cartpole_dqn", "total_steps=600", "agent.learning_starts=100", "agent.train_freq=4",
                 "agent.gradient_steps=1", "agent.buffer_size=1000", "eval.every_steps=300", "eval.episodes=2",
                 "checkpoint.every_steps=300", "progress=false", "eval.video=false", "torch_threads=1")


def _compose(overrides: Sequence[str] = (), run_dir: str | Path | None = None, name: str = "config") -> DictConfig:
    cfg = compose_config(list(overrides), name=name)
    if run_dir is not None:
        with open_dict(cfg):
            cfg.run_dir = str(run_dir)
    return cfg


@pytest.fixture(scope="session")
def compose_cfg() -> Callable[..., DictConfig]:
    """``compose_cfg(overrides, run_dir=None, name="config")``: conf/<name>.yaml with the overrides."""
    return _compose


@pytest.fixture
def tiny_cartpole() -> list[str]:
    """A fresh list each test (tests append to it)."""
    return list(TINY_CARTPOLE)
