"""The four plug-ins of the assignment (docs/assignment.md), their interfaces and early checks.

A student's reward function, preprocessing wrapper, Q-network and exploration policy live in
their own file and are picked with one ``_target_`` override; nothing in the package changes:

    python train.py reward.fn._target_=my_reward.my_reward                   # r = fn(transition)
    python train.py preprocess.wrappers.student._target_=my_wrapper.MyWrapper # env -> env
    python train.py model._target_=my_net.MyQNetwork                          # (obs_shape, n_actions)
    python train.py exploration._target_=my_policy.MyPolicy                   # (q, step, rng) -> a

Each one is checked on a real observation before any training time is spent
(``check_plugins``); a broken one stops the run with one line naming the plug-in, what it
gave and what is allowed (``PluginError``).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch
from hydra.errors import InstantiationException
from hydra.utils import get_object, instantiate
from omegaconf import DictConfig, OmegaConf

from orbcatch.agents.dqn import epsilon_greedy


class PluginError(ValueError):
    """A student's plug-in broke its interface; the message names it and what is allowed."""


# --- building a plug-in from its config node ---------------------------------------------
def target_of(node: Any) -> str | None:
    """The ``_target_`` of a config node, or None when the slot is empty (``_target_: null``)."""
    if node is None or not OmegaConf.is_dict(node) and not isinstance(node, dict):
        return None
    return node.get("_target_")


def build(node: Any, key: str, partial_functions: bool = True, partial_classes: bool = False) -> Any:
    """Instantiate ``node``; a function target becomes ``functools.partial`` (its other keys are
    keyword arguments), a class is called with them -- or partial too, for wrappers (the env
    comes later).  An explicit ``_partial_`` key wins.  Import errors become one line."""
    target = target_of(node)
    try:
        obj = get_object(target)
    except Exception as err:  # hydra raises ImportError or its own; one line either way
        raise PluginError(f"{key}._target_ = {target!r} cannot be imported ({str(err).splitlines()[0]}); "
                          "allowed: a dotted path importable from the current directory, "
                          "e.g. examples.student.reward.closer_to_the_orb") from err
    partial = partial_classes if inspect.isclass(obj) else partial_functions
    if "_partial_" in node:
        partial = bool(node["_partial_"])
    try:
        return instantiate(node, _partial_=partial)
    except InstantiationException as err:
        raise PluginError(f"{key}: building {target} failed ({str(err).splitlines()[-1].strip()}); "
                          f"allowed: the keyword arguments its signature takes") from err


# --- 1. reward function ------------------------------------------------------------------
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


# --- 2. preprocessing wrapper ------------------------------------------------------------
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


# --- 3. Q-network ------------------------------------------------------------------------
def build_model(node: Any, obs_shape: tuple[int, ...], n_actions: int) -> Any:
    """``instantiate(cfg.model, obs_shape=..., n_actions=...)`` with a one-line error."""
    target, keys = target_of(node), sorted(k for k in node if not str(k).startswith("_"))
    try:
        return instantiate(node, obs_shape=obs_shape, n_actions=n_actions)
    except InstantiationException as err:
        raise PluginError(f"model {target} could not be built with obs_shape={obs_shape}, n_actions={n_actions}"
                          f"{', ' + ', '.join(keys) if keys else ''} ({str(err).splitlines()[-1].strip()}); "
                          "allowed: a class or function taking these keywords (or **kwargs)") from err


def check_q_network(net: torch.nn.Module, obs: np.ndarray, n_actions: int, name: str) -> None:
    """``net(obs)`` for a batch (batch, *obs_shape) as the env gives it (uint8 pixels are not
    scaled) must be a differentiable float tensor (batch, n_actions) of finite Q-values."""
    params = [p for p in net.parameters() if p.requires_grad]
    if not params:
        raise PluginError(f"model {name} has no trainable parameters; allowed: an nn.Module with layers")
    batch, was_training = torch.as_tensor(obs, device=params[0].device), net.training
    net.eval()  # no BatchNorm statistics are touched by the check
    try:
        q = net(batch)
    except Exception as err:
        raise PluginError(f"model {name} failed on a batch of shape {tuple(batch.shape)} {batch.dtype} "
                          f"({type(err).__name__}: {str(err).splitlines()[0]}); allowed: forward(obs) with "
                          "obs (batch, *obs_shape) as the env gives it") from err
    finally:
        net.train(was_training)
    want = (len(obs), n_actions)
    if not torch.is_tensor(q):
        raise PluginError(f"model {name} returned {type(q).__name__}; allowed: a torch.Tensor {want}")
    if tuple(q.shape) != want:
        raise PluginError(f"model {name} returned shape {tuple(q.shape)} for a batch of {len(obs)} "
                          f"observations; allowed: (batch, n_actions) = {want}")
    if not q.is_floating_point():
        raise PluginError(f"model {name} returned dtype {q.dtype}; allowed: a float tensor (Q-values)")
    if not torch.isfinite(q).all():
        raise PluginError(f"model {name} returned non-finite Q-values; allowed: finite floats")
    if not q.requires_grad:
        raise PluginError(f"model {name} returned Q-values without a gradient (detached, or computed "
                          "outside torch); allowed: a differentiable function of its parameters")


# --- 4. exploration policy ---------------------------------------------------------------
class ExplorationPolicy(Protocol):
    """``policy(q_values, global_step, rng) -> actions``.

    ``q_values``: (n_envs, n_actions) float32, Q(s, .; theta) of the current states;
    ``global_step``: env steps so far; ``rng``: the run's generator (use it, not np.random,
    so runs repeat and resume exactly).  Returns (n_envs,) integers in [0, n_actions).
    An ``epsilon`` attribute, if present, is logged as ``charts/epsilon``.
    """

    def __call__(self, q_values: np.ndarray, global_step: int, rng: np.random.Generator) -> np.ndarray: ...


class LinearEpsilonGreedy:
    """The slide's epsilon-greedy with a linearly decaying epsilon (Mnih et al. 2015):

        epsilon_t = eps_0 + (eps_1 - eps_0) min(t / (fraction * total_steps), 1)
        a = uniform random action with probability epsilon_t, else argmax_a Q(s, a).

    Draws exactly as ``DQNAgent.act`` does, so it reproduces the built-in run bit for bit.
    """

    def __init__(self, initial_epsilon: float = 1.0, final_epsilon: float = 0.02,
                 exploration_fraction: float = 0.1, total_steps: int = 60000) -> None:
        self.initial, self.final = initial_epsilon, final_epsilon
        self.duration = max(int(exploration_fraction * total_steps), 1)
        self.epsilon = initial_epsilon

    def __call__(self, q_values: np.ndarray, global_step: int, rng: np.random.Generator) -> np.ndarray:
        self.epsilon = self.initial + (self.final - self.initial) * min(global_step / self.duration, 1.0)
        n, n_actions = q_values.shape
        return epsilon_greedy(lambda: q_values.argmax(axis=1), n, n_actions, self.epsilon, rng)


def build_exploration(cfg: DictConfig) -> ExplorationPolicy | None:
    """The ``exploration`` group's policy, or None for the agent's own epsilon-greedy."""
    node = cfg.get("exploration")
    return None if target_of(node) is None else build(node, "exploration")


def check_exploration(policy: ExplorationPolicy, n_actions: int, n_envs: int, total_steps: int) -> None:
    """Call the policy at the first and the last step on made-up Q-values (its own generator,
    so the run's random stream is untouched); it must give one valid action per env."""
    name = _name(policy)
    q = np.tile(np.arange(n_actions, dtype=np.float32), (n_envs, 1))  # (n_envs, n_actions)
    for step in (0, total_steps):
        try:
            out = policy(q.copy(), step, np.random.default_rng(0))
        except Exception as err:
            raise PluginError(f"exploration {name} failed on q_values {q.shape} at step {step} "
                              f"({type(err).__name__}: {str(err).splitlines()[0]}); allowed: "
                              "policy(q_values, global_step, rng) -> actions") from err
        a = np.asarray(out)
        if a.shape != (n_envs,):
            raise PluginError(f"exploration {name} returned shape {a.shape} for {n_envs} env(s); allowed: "
                              f"one action per env, shape ({n_envs},)")
        if not np.issubdtype(a.dtype, np.integer):
            raise PluginError(f"exploration {name} returned dtype {a.dtype}; allowed: integer actions")
        if a.min() < 0 or a.max() >= n_actions:
            raise PluginError(f"exploration {name} returned actions {a.tolist()}; allowed: 0..{n_actions - 1}")


# --- all four, before training -----------------------------------------------------------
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


def _name(obj: Any) -> str:
    target = getattr(obj, "func", obj)  # a functools.partial names its function
    if not (inspect.isfunction(target) or inspect.isclass(target)):
        target = type(target)
    return f"{target.__module__}.{target.__qualname__}"


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
