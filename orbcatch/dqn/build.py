"""Build the DQN chapter's parts from the config: checks, the agent, the replay memory."""

from __future__ import annotations

import math

import gymnasium as gym
import torch
from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf

from orbcatch.config.build import env_factory, q_network
from orbcatch.config.checks import require
from orbcatch.dqn.agent import LOSSES, OPTIMIZERS, DQNAgent
from orbcatch.dqn.augment import AUGMENTS, make_augment
from orbcatch.dqn.aux_state import AuxStateDQNAgent
from orbcatch.dqn.fast import IMPLS, select_impl
from orbcatch.dqn.replay import ReplayMemory
from orbcatch.dqn.shared_replay import check_actor_learner
from orbcatch.errors import ConfigError


def check_dqn(cfg: DictConfig) -> None:
    a = cfg.agent
    require(a.lr > 0, "agent.lr", a.lr, "> 0")
    require(0 <= a.gamma <= 1, "agent.gamma", a.gamma, "in [0, 1]")
    require(a.batch_size >= 1, "agent.batch_size", a.batch_size, "an integer >= 1")
    require(a.buffer_size >= 1, "agent.buffer_size", a.buffer_size, "an integer >= 1")
    if a.batch_size > a.buffer_size:
        raise ConfigError(f"agent.batch_size = {a.batch_size} is larger than agent.buffer_size = "
                          f"{a.buffer_size}; allowed: batch_size <= buffer_size")
    require(a.learning_starts >= 0, "agent.learning_starts", a.learning_starts, "an integer >= 0")
    require(a.train_freq >= 1, "agent.train_freq", a.train_freq, "an integer >= 1")
    require(a.gradient_steps >= 1, "agent.gradient_steps", a.gradient_steps, "an integer >= 1")
    require(a.target_update_interval >= 1, "agent.target_update_interval", a.target_update_interval, "an integer >= 1")
    require(0 < a.tau <= 1, "agent.tau", a.tau, "in (0, 1]")
    require(0 < a.exploration_fraction <= 1, "agent.exploration_fraction", a.exploration_fraction, "in (0, 1]")
    for key in ("initial_epsilon", "final_epsilon"):
        require(0 <= a[key] <= 1, f"agent.{key}", a[key], "in [0, 1]")
    require(a.loss in LOSSES, "agent.loss", a.loss, str(list(LOSSES)))
    require(a.optimizer in OPTIMIZERS, "agent.optimizer", a.optimizer, str(list(OPTIMIZERS)))
    require(a.max_grad_norm is None or a.max_grad_norm > 0, "agent.max_grad_norm", a.max_grad_norm, "> 0 or null")
    require(a.n_step >= 1, "agent.n_step", a.n_step, "an integer >= 1")
    require(0 <= a.per_alpha <= 1, "agent.per_alpha", a.per_alpha, "in [0, 1]")
    require(0 <= a.per_beta0 <= 1, "agent.per_beta0", a.per_beta0, "in [0, 1]")
    require(a.get("augment") in AUGMENTS, "agent.augment", a.get("augment"), str(list(AUGMENTS)))
    keep = a.get("augment_keep_rows", 0)
    require(isinstance(keep, int) and not isinstance(keep, bool) and keep >= 0, "agent.augment_keep_rows", keep,
            "an integer >= 0 (the top rows the shift leaves in place)")
    require(a.get("impl", "auto") in IMPLS, "agent.impl", a.get("impl"), str(list(IMPLS)))
    agent_class(cfg)  # importable and a DQNAgent subclass
    check_aux_state(cfg)
    check_actor_learner(cfg)  # agent.actor_learner's keys (orbcatch/dqn/actor_learner.py)


def aux_weight(cfg: DictConfig) -> float:
    """``agent.aux_state_weight``: lambda of the auxiliary state loss (dqn/aux_state.py), 0 = off."""
    return float(cfg.agent.get("aux_state_weight", 0.0) or 0.0)


def aux_state_size(cfg: DictConfig) -> int:
    """d, the length of the state vector x(s) the auxiliary head predicts (0 with the loss off)."""
    if not aux_weight(cfg):
        return 0
    env = env_factory(cfg)()
    try:
        return int(env.unwrapped.state_size)
    finally:
        env.close()


def check_aux_state(cfg: DictConfig) -> None:
    """The auxiliary state loss's key and what it cannot be combined with, one line each."""
    a, weight = cfg.agent, cfg.agent.get("aux_state_weight", 0.0)
    number = isinstance(weight, (int, float)) and not isinstance(weight, bool) and math.isfinite(weight)
    require(weight is None or (number and weight >= 0), "agent.aux_state_weight", weight, "a finite number >= 0 (0: off)")
    if not aux_weight(cfg):
        return
    model = str(cfg.model.get("_target_", ""))
    if model.endswith(".mlp"):
        raise ConfigError(f"agent.aux_state_weight = {weight} needs a conv torso, model is {model}; allowed: "
                          "model=small_cnn, nature_cnn, dueling_small_cnn or dueling_nature_cnn")
    obs_type = OmegaConf.select(cfg, "env.kwargs.obs_type")
    if cfg.env.get("family") != "orbcatch" or obs_type != "pixels":
        raise ConfigError(f"agent.aux_state_weight = {weight} needs OrbCatch from pixels (its state vector is "
                          f"the target); env {cfg.env.get('id')} with obs_type {obs_type!r}; allowed: "
                          "an OrbCatch env with env.kwargs.obs_type=pixels, or agent.aux_state_weight=0")
    for key, bad, allowed in (("agent_class", a.get("agent_class"), "null"),
                              ("impl", a.get("impl", "auto") if a.get("impl", "auto") == "fast" else None, "auto or textbook"),
                              ("actor_learner", a.get("actor_learner") if a.get("actor_learner") is True else None,
                               "false or auto")):
        if bad:
            raise ConfigError(f"agent.{key} = {bad!r} with agent.aux_state_weight = {weight}: the auxiliary loss is "
                              f"its own agent (orbcatch/dqn/aux_state.py) in one process; allowed: agent.{key}={allowed}")


def agent_class(cfg: DictConfig) -> type[DQNAgent]:
    """``agent.agent_class``: a student's ``DQNAgent`` subclass (dotted path), or DQNAgent."""
    path = cfg.agent.get("agent_class")
    if not path:
        return DQNAgent
    try:
        cls = get_object(str(path))
    except Exception as err:
        raise ConfigError(f"agent.agent_class = {path!r} cannot be imported ({str(err).splitlines()[0]}); "
                          "allowed: a dotted path to a DQNAgent subclass, e.g. my_dqn.MyDQN") from err
    if not (isinstance(cls, type) and issubclass(cls, DQNAgent)):
        raise ConfigError(f"agent.agent_class = {path!r} is not a subclass of orbcatch.dqn.agent.DQNAgent; "
                          "allowed: class MyDQN(DQNAgent) overriding td_target, loss or update")
    return cls


def dqn_agent(cfg: DictConfig, obs_shape: tuple[int, ...], n_actions: int, device: torch.device) -> DQNAgent:
    """The configured agent: the textbook ``DQNAgent`` (or a subclass), or its speed path
    ``FastDQNAgent`` where that is the same computation (``agent.impl``, dqn/fast.py); with
    ``agent.aux_state_weight > 0`` the DQN with the auxiliary state loss (dqn/aux_state.py)."""
    a, net = cfg.agent, q_network(cfg, obs_shape, n_actions)
    kwargs = dict(lr=a.lr, gamma=a.gamma, loss=a.loss, optimizer=a.optimizer, max_grad_norm=a.max_grad_norm,
                  double_dqn=a.double_dqn, tau=a.tau, adam_eps=a.adam_eps, device=device, seed=cfg.seed)
    if aux_weight(cfg):
        return AuxStateDQNAgent(net, n_actions, aux_dim=aux_state_size(cfg), aux_weight=aux_weight(cfg), **kwargs)
    cls = select_impl(a.get("impl", "auto"), agent_class(cfg), net)
    return cls(net, n_actions, **kwargs)


def replay_memory(cfg: DictConfig, obs_space: gym.spaces.Box, num_envs: int) -> ReplayMemory:
    a, stack = cfg.agent, int(cfg.preprocess.get("frame_stack", 1)) if "preprocess" in cfg else 1
    # frame de-duplication needs the stack as it is; a student's wrapper that reshapes it
    # (an extra channel, say) gets whole observations stored instead
    is_stacked = stack > 1 and len(obs_space.shape) >= 3 and obs_space.shape[0] == stack
    return ReplayMemory(a.buffer_size, obs_space.shape, obs_space.dtype, n_envs=num_envs,
                        frame_stack=stack if is_stacked else 1, n_step=a.n_step, gamma=a.gamma,
                        prioritized=a.prioritized, alpha=a.per_alpha, seed=cfg.seed,
                        augment=make_augment(a.get("augment"), a.get("augment_pad", 4), tuple(obs_space.shape),
                                             a.get("augment_keep_rows", 0)),
                        aux_dim=aux_state_size(cfg))
