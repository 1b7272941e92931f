"""Model-free control: SARSA (on-policy) and Q-learning (off-policy).

Both learn Q(s, a) from ``(s, a, r, s')`` while acting with an explorer (epsilon-greedy or
Boltzmann, ``exploration.py``); they differ only in the TD target (lecture 001: "SARSA differs from
Q-learning by taking V(s) = Q(s, pi(s))").
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from orbcatch.tabular.exploration import Explorer, LearningRate
from orbcatch.tabular.learning import LearningResult, first_reset, table_sizes


def q_learning_update(Q: np.ndarray, s: int, a: int, r: float, s_next: int, terminated: bool,
                      gamma: float, alpha: float) -> float:
    """Lecture 002: ``Q(s, a) := (1 - alpha) Q(s, a) + alpha [r + gamma max_a' Q(s', a')]``.

    With alpha = 1 this is lecture 000's deterministic rule ``Q(s, a) <- r + gamma max_a' Q(s', a')``.
    No bootstrap from a terminal s'. Returns the TD error.
    """
    td_target = r + (0.0 if terminated else gamma * Q[s_next].max())
    td_error = td_target - Q[s, a]
    Q[s, a] += alpha * td_error
    return td_error


def q_learning(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate, explorer: Explorer,
               rng: np.random.Generator, Q: np.ndarray | None = None,
               stop_when: Callable[[np.ndarray], bool] | None = None) -> LearningResult:
    """Lecture 000 'Q-Learning Algorithm (3)': choose a, execute it, observe r and s', update, s <- s'.

    ``stop_when(Q)``, checked after each episode, ends training early (e.g. once Q is optimal).
    """
    S, A = table_sizes(env)
    Q = np.zeros((S, A)) if Q is None else Q
    result = LearningResult(Q.max(axis=1), Q)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        done, ret, length = False, 0.0, 0
        while not done:
            a = explorer(Q[s], rng)
            s_next, r, terminated, truncated, _ = env.step(a)
            q_learning_update(Q, s, a, r, int(s_next), terminated, gamma, alpha(s, a))
            s, done, ret, length = int(s_next), terminated or truncated, ret + r, length + 1
        result.updates += length
        result.log_episode(ret, length)
        if stop_when is not None and stop_when(Q):
            break
    result.values = Q.max(axis=1)
    return result


def sarsa(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate, explorer: Explorer,
          rng: np.random.Generator) -> LearningResult:
    """SARSA (Sutton & Barto 6.4): ``Q(s, a) += alpha [r + gamma Q(s', a') - Q(s, a)]`` with a' the
    action the explorer really takes next, so the exploration's risk is part of the values.
    """
    S, A = table_sizes(env)
    Q = np.zeros((S, A))
    result = LearningResult(Q.max(axis=1), Q)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        a = explorer(Q[s], rng)
        done, ret, length = False, 0.0, 0
        while not done:
            s_next, r, terminated, truncated, _ = env.step(a)
            a_next = explorer(Q[s_next], rng)
            td_target = r + (0.0 if terminated else gamma * Q[s_next, a_next])
            Q[s, a] += alpha(s, a) * (td_target - Q[s, a])
            s, a = int(s_next), a_next
            done, ret, length = terminated or truncated, ret + r, length + 1
        result.updates += length
        result.log_episode(ret, length)
    result.values = Q.max(axis=1)
    return result
