"""Shared test set-up: headless pygame and matplotlib, and the fixtures every test module may use.

* ``compose_cfg(overrides, run_dir=None)`` -- the project's Hydra config (``orbcatch.config.compose``),
  with ``run_dir`` set when given (``train(cfg)`` then writes there);
* ``tiny_cartpole`` -- overrides for a 600-step run of the tuned CartPole DQN (``experiment=cartpole_dqn``)
  with evaluations and checkpoints at steps 300 and 600: seconds on one thread;
* ``tensorboard(run_dir)`` -- the run's ``tb/`` events, every scalar, histogram and image kept;
  ``scalars(run_dir, tag)`` -- one scalar's ``[(step, value), ...]``.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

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


def _tensorboard(run_dir: str | Path) -> Any:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(Path(run_dir) / "tb"), size_guidance={"scalars": 0, "histograms": 0, "images": 0})
    acc.Reload()
    return acc


@pytest.fixture(scope="session")
def tensorboard() -> Callable[[str | Path], Any]:
    """``tensorboard(run_dir)``: an ``EventAccumulator`` over ``<run_dir>/tb``, loaded."""
    return _tensorboard


@pytest.fixture(scope="session")
def scalars() -> Callable[[str | Path, str], list[tuple[int, float]]]:
    """``scalars(run_dir, tag)``: the logged ``(step, value)`` pairs of one scalar tag."""
    return lambda run_dir, tag: [(e.step, e.value) for e in _tensorboard(run_dir).Scalars(tag)]


# The modules whose tests take 15-80 s each (multiruns, benchmarks, two-process runs; `./dev test`
# prints the slowest 15).  Collected first, they start on the two workers at once instead of
# leaving one of them a minute's tail at the end of the suite.
LONG_FIRST = ("test_benchmark.py", "test_sweeps.py", "test_requeue.py", "test_actor_learner.py", "test_ladder.py",
              "test_stop.py", "test_atari_env.py", "test_atari_learning.py")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    rank = {name: i for i, name in enumerate(LONG_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(LONG_FIRST)))  # stable: the rest keep their order
