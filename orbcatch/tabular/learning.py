"""What every model-free learner returns, and the small pieces their loops share."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np


@dataclass
class LearningResult:
    """The learned table(s) and the learning curve (one entry per training episode)."""

    values: np.ndarray  # (S,) V, or max_a Q for the control methods
    q: np.ndarray | None = None  # (S, A) for the control methods
    episode_returns: list[float] = field(default_factory=list)  # undiscounted sum of rewards
    episode_lengths: list[int] = field(default_factory=list)
    env_steps: int = 0
    updates: int = 0  # table updates, replayed ones included
    extras: dict[str, Any] = field(default_factory=dict)  # e.g. the estimated model

    def log_episode(self, episodic_return: float, length: int) -> None:
        self.episode_returns.append(float(episodic_return))
        self.episode_lengths.append(int(length))
        self.env_steps += int(length)


def table_sizes(env: gym.Env) -> tuple[int, int]:
    """(S, A) of an environment with Discrete observation and action spaces."""
    obs, act = env.observation_space, env.action_space
    if not isinstance(obs, gym.spaces.Discrete) or not isinstance(act, gym.spaces.Discrete):
        raise ValueError(f"tabular learners need Discrete observations and actions, got {obs} and {act}")
    return int(obs.n), int(act.n)


def sample_action(pi_row: np.ndarray, rng: np.random.Generator) -> int:
    """a ~ pi(s, .) for a stochastic policy row."""
    return int(np.searchsorted(np.cumsum(pi_row), rng.random() * pi_row.sum(), "right"))


def first_reset(env: gym.Env, rng: np.random.Generator, episode: int) -> int:
    """Seed the environment from the run's generator on the first episode only (one seed per run)."""
    s, _ = env.reset(seed=int(rng.integers(2**31 - 1)) if episode == 0 else None)
    return int(s)
