"""Build a run's parts from its config: env factory, Q-network, DQN agent, replay memory.

Components with a ``_target_`` (the model, preprocessing wrappers, ``reward.fn``) are built
with ``hydra.utils.instantiate``, so a student's own class plugs in with one override
(``orbcatch.extensions`` has the interfaces and their checks).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

import gymnasium as gym
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch import extensions
from orbcatch.agents.dqn import DQNAgent
from orbcatch.replay import ReplayMemory
from orbcatch.wrappers import make_env


def _plain(node: Any) -> dict[str, Any]:
    return OmegaConf.to_container(node, resolve=True) if node else {}


def env_kwargs(cfg: DictConfig) -> dict[str, Any]:
    """The env's keyword arguments; OrbCatch also gets the reward shaping terms and gamma."""
    kwargs = _plain(cfg.env.get("kwargs"))
    terms = _plain(cfg.reward.get("terms")) if "reward" in cfg else {}
    if cfg.env.get("family") == "orbcatch":
        kwargs["shaping"] = terms
        kwargs["gamma"] = float(cfg.agent.get("gamma", 0.99))
    elif terms:
        raise ValueError(f"reward terms {sorted(terms)} only apply to OrbCatch, not {cfg.env.id}; "
                         "allowed: reward=sparse for other envs")
    return kwargs


def env_factory(cfg: DictConfig) -> Callable[..., gym.Env]:
    """``factory(render_mode=None) -> env`` with the run's preprocessing (train and eval alike)."""
    pre = OmegaConf.to_container(cfg.preprocess, resolve=True) if "preprocess" in cfg else {}
    pre["wrappers"] = extensions.build_wrappers(pre.pop("wrappers", None))  # a student's, if any
    kwargs, make_reward = env_kwargs(cfg), extensions.reward_factory(cfg)

    def factory(render_mode: str | None = None) -> gym.Env:
        return make_env(cfg.env.id, kwargs, cfg.env.get("max_episode_steps"), pre, render_mode,
                        reward_fn=make_reward() if make_reward else None)

    return factory


def vector_env(factory: Callable[..., gym.Env], num_envs: int) -> gym.vector.VectorEnv:
    """SyncVectorEnv in SAME_STEP autoreset mode: the final obs of an ended episode is in
    ``infos["final_obs"]`` and the returned obs is already the next episode's first."""
    return gym.vector.SyncVectorEnv([partial(factory) for _ in range(num_envs)],
                                    autoreset_mode=gym.vector.AutoresetMode.SAME_STEP)


def q_network(cfg: DictConfig, obs_shape: tuple[int, ...], n_actions: int) -> torch.nn.Module:
    net = extensions.build_model(cfg.model, tuple(obs_shape), int(n_actions))
    if not isinstance(net, torch.nn.Module):
        raise TypeError(f"model {cfg.model.get('_target_')} built a {type(net).__name__}; "
                        "allowed: a torch.nn.Module mapping (batch, *obs_shape) to (batch, n_actions)")
    return net


def dqn_agent(cfg: DictConfig, obs_shape: tuple[int, ...], n_actions: int, device: torch.device) -> DQNAgent:
    a = cfg.agent
    return DQNAgent(q_network(cfg, obs_shape, n_actions), n_actions, lr=a.lr, gamma=a.gamma, loss=a.loss,
                    optimizer=a.optimizer, max_grad_norm=a.max_grad_norm, double_dqn=a.double_dqn,
                    tau=a.tau, adam_eps=a.adam_eps, device=device, seed=cfg.seed)


def replay_memory(cfg: DictConfig, obs_space: gym.spaces.Box, num_envs: int) -> ReplayMemory:
    a, stack = cfg.agent, int(cfg.preprocess.get("frame_stack", 1)) if "preprocess" in cfg else 1
    # frame de-duplication needs the stack as it is; a student's wrapper that reshapes it
    # (an extra channel, say) gets whole observations stored instead
    is_stacked = stack > 1 and len(obs_space.shape) >= 3 and obs_space.shape[0] == stack
    return ReplayMemory(a.buffer_size, obs_space.shape, obs_space.dtype, n_envs=num_envs,
                        frame_stack=stack if is_stacked else 1, n_step=a.n_step, gamma=a.gamma,
                        prioritized=a.prioritized, alpha=a.per_alpha, seed=cfg.seed)
