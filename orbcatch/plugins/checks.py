"""All four plug-ins checked on one real env step before any training time is spent."""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch.plugins.build import PluginError, target_of
from orbcatch.plugins.exploration import ExplorationPolicy, check_exploration
from orbcatch.plugins.model import check_q_network
from orbcatch.plugins.wrappers import check_env


def check_plugins(cfg: DictConfig, env_factory: Callable[..., gym.Env], q_network: torch.nn.Module,
                  exploration: ExplorationPolicy | None, n_actions: int) -> None:
    """One env step through the run's full pipeline (reward fn, wrappers), one forward pass of
    the network on those two observations, and two calls of the exploration policy."""
    env = env_factory()
    try:
        wrappers = OmegaConf.select(cfg, "preprocess.wrappers") or {}
        names = [t for t in map(target_of, wrappers.values() if OmegaConf.is_dict(wrappers) else wrappers) if t]
        first, second = check_env(env, f"preprocess wrapper {', '.join(names)}" if names else f"env {cfg.env.id}")
    finally:
        env.close()
    if int(env.action_space.n) != n_actions:
        raise PluginError(f"the env has {env.action_space.n} actions but the agent {n_actions}")
    check_q_network(q_network, np.stack([first, second]), n_actions, str(cfg.model.get("_target_")))
    if exploration is not None:
        check_exploration(exploration, n_actions, int(cfg.num_envs), int(cfg.total_steps))
