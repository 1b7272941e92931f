"""The one place where agents are known: the ``Agent`` protocol and ``{family: AgentSpec}``.

Training (``orbcatch/training.py``), evaluation and checkpoints (``orbcatch/tools/evaluate.py``)
and the benchmarks meet every agent through this table.  Adding an agent is one file (its
loop and its agent class) and one line in ``AGENTS``; an agent of your own, outside the
package, needs no line at all: ``agent.family=my_package.my_agent.SPEC`` names its spec.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch
from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf

from orbcatch.config.build import env_factory
from orbcatch.dqn.build import check_dqn, dqn_agent
from orbcatch.dqn.loop import train_dqn
from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import CheckpointError
from orbcatch.experiment.context import RunContext
from orbcatch.fitted_q.build import check_fitted_q, nfq_agent
from orbcatch.fitted_q.loop import train_nfq
from orbcatch.tabular.runner import run_tabular


def _train_sb3(ctx: RunContext) -> dict[str, Any]:
    from orbcatch.baselines.sb3_dqn import train_sb3_dqn  # SB3 is imported by its own runs only (~0.5 s)

    return train_sb3_dqn(ctx)


def _load_sb3(cfg: DictConfig, shape: tuple[int, ...], n: int, device: torch.device) -> Any:
    from orbcatch.baselines.sb3_dqn import load_sb3_agent

    return load_sb3_agent(cfg, device)


class Agent(Protocol):
    """What training, evaluation and checkpoints need of an agent.  Its learning step --
    ``update(batch)`` (DQN) or ``fit(patterns)`` (fitted Q-iteration) -- is its loop's business."""

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        """epsilon-greedy actions (n_envs,) for a batch of observations (n_envs, *obs_shape)."""
    def state_dict(self) -> dict[str, Any]: ...
    def load_state_dict(self, state: dict[str, Any]) -> None: ...


@dataclass(frozen=True)
class AgentSpec:
    """One agent family.

    ``check(cfg)``: config checks before any work (raise ``ConfigError``); ``train(ctx)``: the
    loop, run context in, ``eval.json``'s result out; ``build(cfg, obs_shape, n_actions,
    device)``: a fresh agent to load a checkpoint into (None: no checkpoints).  A family that
    keeps its own run directory (the tabular solvers) gives ``run(cfg, run_dir)`` instead.
    """

    check: Callable[[DictConfig], None] | None = None
    train: Callable[[RunContext], dict[str, Any]] | None = None
    build: Callable[[DictConfig, tuple[int, ...], int, torch.device], Agent] | None = None
    run: Callable[[DictConfig, Path], dict[str, Any]] | None = None


AGENTS: dict[str, AgentSpec] = {
    "online": AgentSpec(check=check_dqn, train=train_dqn, build=dqn_agent),          # dqn, double_dqn, rainbow_lite
    "nfq": AgentSpec(check=check_fitted_q, train=train_nfq, build=nfq_agent),        # nfq, fqi_trees
    "sb3": AgentSpec(train=_train_sb3, build=_load_sb3),
    "tabular": AgentSpec(run=run_tabular),                                            # the lectures' DP and TD
}


def lookup(family: Any) -> AgentSpec:
    """``AGENTS[family]``, or the ``AgentSpec`` at the dotted path ``family`` (your own agent)."""
    if isinstance(family, str) and family in AGENTS:
        return AGENTS[family]
    if isinstance(family, str) and "." in family:
        try:
            spec = get_object(family)
        except Exception as err:
            raise ConfigError(f"agent.family = {family!r} cannot be imported ({str(err).splitlines()[0]}); "
                              f"allowed: {sorted(AGENTS)} or a dotted path to an AgentSpec") from err
        if isinstance(spec, AgentSpec):
            return spec
        if callable(getattr(spec, "run", None)):  # a lecture system's spec (irl, backgammon, ...): it sits
            return AgentSpec(check=getattr(spec, "check", None), run=spec.run)  # below this layer, so duck-typed
        raise ConfigError(f"agent.family = {family!r} is a {type(spec).__name__}, not an AgentSpec; "
                          "allowed: a dotted path to an orbcatch.registry.AgentSpec")
    raise ConfigError(f"agent.family = {family!r} is unknown; allowed: {sorted(AGENTS)} "
                      "or a dotted path to an AgentSpec (my_agent.SPEC)")


def env_spaces(cfg: DictConfig) -> tuple[gym.Space, int]:
    """The observation space and number of actions of the config's env, as the agent sees it."""
    env = env_factory(cfg)()
    try:
        return env.observation_space, int(env.action_space.n)
    finally:
        env.close()


def load_agent(state: dict[str, Any], device: torch.device) -> tuple[Agent, DictConfig]:
    """The agent of a checkpoint, rebuilt from its config and loaded, and that config."""
    cfg = OmegaConf.create(state["config"])
    family = cfg.agent.get("family")
    spec = lookup(family)
    if spec.build is None:
        raise CheckpointError(f"checkpoint {state['path']!r} holds agent family {family!r}, which has no "
                              f"checkpoints; allowed: {[k for k, v in AGENTS.items() if v.build]}")
    space, n_actions = env_spaces(cfg)
    agent = spec.build(cfg, space.shape, n_actions, device)
    try:
        agent.load_state_dict(state["agent"])
    except (KeyError, RuntimeError, ValueError) as err:
        raise CheckpointError(f"checkpoint {state['path']!r} does not match its config's agent "
                              f"({type(err).__name__}: {str(err).splitlines()[0]})") from err
    return agent, cfg
