"""Plug-in 4, the exploration policy (task 4), and the project's one epsilon-greedy and one schedule."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np
from omegaconf import DictConfig

from orbcatch.plugins.build import PluginError, _name, build, target_of


def epsilon_greedy(greedy: Callable[[], np.ndarray], n: int, n_actions: int, epsilon: float,
                   rng: np.random.Generator) -> np.ndarray:
    """For each of ``n`` envs: a uniform random action with probability epsilon, else the
    greedy ``argmax_a Q(s, a)`` from ``greedy()`` -- called only if some env exploits, so a
    fully random step (epsilon = 1 at the start) costs no forward pass, and a greedy one
    (epsilon = 0, evaluation) draws nothing from ``rng``."""
    if epsilon <= 0.0:
        return greedy()
    explore = rng.random(n) < epsilon
    if explore.all():
        return rng.integers(0, n_actions, n)
    actions = greedy()
    if explore.any():
        actions[explore] = rng.integers(0, n_actions, int(explore.sum()))
    return actions


def linear_schedule(start: float, end: float, duration: int, t: int) -> float:
    """x_t = start + (end - start) * min(t / duration, 1): the slide's decaying epsilon (and PER's beta)."""
    return start + (end - start) * min(t / max(duration, 1), 1.0)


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
        self.epsilon = linear_schedule(self.initial, self.final, self.duration, global_step)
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
