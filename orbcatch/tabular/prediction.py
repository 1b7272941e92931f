"""Model-free policy evaluation: first-visit Monte Carlo, TD(0), TD(lambda).

Each estimates V^pi of a fixed policy ``pi`` (an (S, A) matrix) from sampled episodes only.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from orbcatch.tabular.exploration import LearningRate
from orbcatch.tabular.learning import LearningResult, first_reset, sample_action, table_sizes


def first_visit_monte_carlo(env: gym.Env, policy: np.ndarray, *, episodes: int, gamma: float,
                            rng: np.random.Generator) -> LearningResult:
    """Lecture 001 'Monte Carlo Sampling': V(s) is the mean of the rewards-to-go z from the first visit
    of s in each epoch, kept incrementally: ``V(s) <- k/(k+1) V(s) + z_{k+1}/(k+1)``.
    """
    S, _ = table_sizes(env)
    V = np.zeros(S)
    visits = np.zeros(S, dtype=np.int64)
    result = LearningResult(V)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        states, rewards = [], []
        done = False
        while not done:
            s_next, r, terminated, truncated, _ = env.step(sample_action(policy[s], rng))
            states.append(s)
            rewards.append(float(r))
            s, done = int(s_next), terminated or truncated
        z = 0.0
        first_return = {}
        for t in reversed(range(len(states))):  # rewards-to-go, backwards; earliest visit wins
            z = rewards[t] + gamma * z
            first_return[states[t]] = z
        for s_visited, z in first_return.items():
            visits[s_visited] += 1
            V[s_visited] += (z - V[s_visited]) / visits[s_visited]
            result.updates += 1
        result.log_episode(sum(rewards), len(states))
    return result


def td0(env: gym.Env, policy: np.ndarray, *, episodes: int, gamma: float, alpha: LearningRate,
        rng: np.random.Generator) -> LearningResult:
    """Lecture 002 'TD(0)': ``V(s) <- V(s) + alpha (r + gamma V(s') - V(s))``; lecture 001: when s' is
    terminal the target is r alone. A truncated episode still bootstraps from V(s').
    """
    S, _ = table_sizes(env)
    V = np.zeros(S)
    result = LearningResult(V)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        done, ret, length = False, 0.0, 0
        while not done:
            s_next, r, terminated, truncated, _ = env.step(sample_action(policy[s], rng))
            td_target = r + (0.0 if terminated else gamma * V[s_next])
            V[s] += alpha(s) * (td_target - V[s])
            s, done, ret, length = int(s_next), terminated or truncated, ret + r, length + 1
        result.updates += length
        result.log_episode(ret, length)
    return result


def td_lambda(env: gym.Env, policy: np.ndarray, *, episodes: int, gamma: float, alpha: LearningRate,
              lambda_: float, trace: str = "accumulating", rng: np.random.Generator) -> LearningResult:
    """TD(lambda), backward view with eligibility traces (Sutton & Barto 12.2; lecture 000's grasping
    learner). Per step: ``delta = r + gamma V(s') - V(s)``; ``e(s) <- e(s) + 1`` (accumulating) or
    ``e(s) <- 1`` (replacing); ``V <- V + alpha delta e``; ``e <- gamma lambda e``.
    lambda = 0 is TD(0); lambda = 1 (accumulating, offline) is every-visit Monte Carlo.
    """
    if trace not in ("accumulating", "replacing"):
        raise ValueError(f"trace = {trace!r}: allowed values are 'accumulating', 'replacing'")
    S, _ = table_sizes(env)
    V = np.zeros(S)
    result = LearningResult(V)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        e = np.zeros(S)  # eligibility traces, reset each episode
        done, ret, length = False, 0.0, 0
        while not done:
            s_next, r, terminated, truncated, _ = env.step(sample_action(policy[s], rng))
            delta = r + (0.0 if terminated else gamma * V[s_next]) - V[s]
            if trace == "accumulating":
                e[s] += 1.0
            else:
                e[s] = 1.0
            V += alpha(s) * delta * e
            e *= gamma * lambda_
            s, done, ret, length = int(s_next), terminated or truncated, ret + r, length + 1
        result.updates += length
        result.log_episode(ret, length)
    return result
