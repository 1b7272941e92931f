"""Plug-in 2, preprocessing wrappers: ``env -> env`` entries of ``preprocess.wrappers`` (task 2)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.plugins.build import PluginError, build, target_of


def build_wrappers(wrappers: Any) -> list[Callable[[gym.Env], gym.Env]]:
    """``preprocess.wrappers`` entries (a dict or a list) -> callables env -> env; empty slots
    (``_target_: null``) are skipped; a class or a function is bound as a partial."""
    entries = wrappers.items() if isinstance(wrappers, dict) else enumerate(wrappers or [])
    return [build(node, f"preprocess.wrappers.{key}", partial_classes=True)
            for key, node in entries if target_of(node) is not None]


def check_env(env: gym.Env, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Reset and step once; both observations must lie in the declared observation space
    (the replay memory and the network are built from it).  Returns the two observations."""
    space = env.observation_space
    if not isinstance(env.action_space, gym.spaces.Discrete):
        raise PluginError(f"{what}: the action space is {env.action_space}; allowed: Discrete(n) for DQN")
    if not isinstance(space, gym.spaces.Box):
        raise PluginError(f"{what}: the observation space is {space}; allowed: a gymnasium.spaces.Box")
    first, _ = env.reset(seed=0)
    out = env.step(0)
    if not isinstance(out, tuple) or len(out) != 5:
        raise PluginError(f"{what}: step() returned {type(out).__name__} of length {len(out)}; allowed: "
                          "(obs, reward, terminated, truncated, info)")
    for when, obs in (("reset()", first), ("step()", out[0])):
        obs = np.asarray(obs)
        if obs.shape != space.shape or obs.dtype != space.dtype:
            raise PluginError(f"{what}: {when} gave an observation of shape {obs.shape} {obs.dtype} but "
                              f"observation_space is {space.shape} {space.dtype}; allowed: the two equal "
                              "(set self.observation_space in your wrapper's __init__)")
    return np.asarray(first), np.asarray(out[0])
