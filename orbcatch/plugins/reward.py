"""Plug-in 1, the reward function: ``r = fn(Transition)`` (assignment task 1)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np
from omegaconf import DictConfig

from orbcatch.plugins.build import PluginError, _name, _short, build, target_of


@dataclass(frozen=True)
class Transition:
    """What a reward function sees of one step ``s --a--> s'``.

    ``state``/``next_state``: OrbCatch's state vector (its layout is in the ``OrbCatchEnv``
    docstring: index 0 basket x in [-1, 1], slot k at 4 + 6k: x, y, vx, vy, +1 good / -1 bad,
    active) even when the agent learns from pixels; the observation for other envs.
    ``reward``: the env's reward (game score of the step + the ``reward`` group's terms).
    ``score``: the unshaped game score of the step (+1 catch, -1 miss, -1 bad catch).
    """

    state: np.ndarray
    action: int
    next_state: np.ndarray
    reward: float
    score: float
    terminated: bool
    truncated: bool
    info: dict[str, Any] = field(default_factory=dict)


RewardFunction = Callable[[Transition], float]


def check_reward(value: Any, name: str) -> float:
    """A reward must be one finite real number per step."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise PluginError(f"reward.fn {name} returned {type(value).__name__} {_short(value)}; "
                          "allowed: one finite float per step (return float(r))")
    if not math.isfinite(float(value)):
        raise PluginError(f"reward.fn {name} returned {value}; allowed: a finite float")
    return float(value)


class CustomReward(gym.Wrapper):
    """Replaces the env's reward by ``reward_fn(Transition)``; applied first, before frame skip,
    so a frame-skipped step earns the sum of its frames' rewards.  ``reward_fn.reset()`` (if it
    has one) is called at every episode start, for rewards with memory."""

    def __init__(self, env: gym.Env, reward_fn: RewardFunction) -> None:
        super().__init__(env)
        self.reward_fn, self.name = reward_fn, _name(reward_fn)
        self._state_of = getattr(env.unwrapped, "_state_vector", None)
        self._state: np.ndarray | None = None

    def _current(self, obs: np.ndarray) -> np.ndarray:
        return self._state_of() if self._state_of is not None else np.asarray(obs)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        if hasattr(self.reward_fn, "reset"):
            self.reward_fn.reset()
        self._state = self._current(obs)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        state, self._state = self._state, self._current(obs)
        t = Transition(state, int(action), self._state, float(reward), float(info.get("score", reward)),
                       bool(terminated), bool(truncated), info)
        return obs, check_reward(self.reward_fn(t), self.name), terminated, truncated, info


def reward_factory(cfg: DictConfig) -> Callable[[], RewardFunction] | None:
    """``cfg.reward.fn`` as a maker of fresh reward functions (one per env), or None."""
    node = cfg.reward.get("fn") if "reward" in cfg else None
    if target_of(node) is None:
        return None
    build(node, "reward.fn")  # fail now, at config time, if it cannot be built
    return lambda: build(node, "reward.fn")
