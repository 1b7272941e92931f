"""TD(lambda) control with eligibility traces: Sarsa(lambda) and Watkins' Q(lambda).

Lecture 000 searches grasps with "TD(lambda)" control; lecture 001 has TD(lambda) prediction
(``prediction.td_lambda``).  Control keeps one trace per state-action pair (Sutton & Barto 1998,
7.5 and 7.6, the backward view):

    delta_t = r_{t+1} + gamma Q(s_{t+1}, a_{t+1}) - Q(s_t, a_t)        (Sarsa(lambda))
    delta_t = r_{t+1} + gamma max_a Q(s_{t+1}, a) - Q(s_t, a_t)        (Watkins' Q(lambda))
    e(s_t, a_t) <- e(s_t, a_t) + 1   (accumulating)   or  1  (replacing)
    Q <- Q + alpha delta_t e ;   e <- gamma lambda e

Watkins' Q(lambda) learns about the greedy policy, so its traces are cut (e <- 0) after an
exploratory action: a_{t+1} not greedy in Q(s_{t+1}, .).  lambda = 0 gives one-step Sarsa and
Q-learning.  No bootstrap from a terminal s'.  Replacing traces are the default: an action that
leaves the state unchanged (a bump into a wall) repeats (s, a), and an accumulating trace then
grows towards 1 / (1 - gamma lambda), so alpha e passes 1 and the update overshoots (Singh &
Sutton 1996); on the 4x3 world at alpha 0.2 Sarsa(0.8) learns the optimal path with replacing
traces and walks into a wall with accumulating ones.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from orbcatch.tabular.exploration import Explorer, LearningRate
from orbcatch.tabular.learning import LearningResult, first_reset, table_sizes


def _lambda_control(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate, explorer: Explorer,
                    rng: np.random.Generator, lambda_: float, trace: str, watkins: bool) -> LearningResult:
    S, A = table_sizes(env)
    Q = np.zeros((S, A))
    result = LearningResult(Q.max(axis=1), Q)
    for episode in range(episodes):
        e = np.zeros_like(Q)
        s = first_reset(env, rng, episode)
        a = explorer(Q[s], rng)
        done, ret, length = False, 0.0, 0
        while not done:
            s_next, r, terminated, truncated, _ = env.step(a)
            s_next = int(s_next)
            a_next = explorer(Q[s_next], rng)
            if watkins:
                greedy = Q[s_next].max()
                bootstrap = greedy
                explored = Q[s_next, a_next] < greedy  # a tie with the greedy value is greedy
            else:
                bootstrap, explored = Q[s_next, a_next], False
            delta = r + (0.0 if terminated else gamma * bootstrap) - Q[s, a]
            e[s, a] = 1.0 if trace == "replacing" else e[s, a] + 1.0
            Q += alpha(s, a) * delta * e
            e *= 0.0 if explored else gamma * lambda_
            s, a = s_next, a_next
            done, ret, length = terminated or truncated, ret + r, length + 1
        result.updates += length
        result.log_episode(ret, length)
    result.values = Q.max(axis=1)
    return result


def sarsa_lambda(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate, explorer: Explorer,
                 rng: np.random.Generator, lambda_: float = 0.8, trace: str = "replacing") -> LearningResult:
    """Sarsa(lambda): on-policy, the trace follows the actions really taken."""
    return _lambda_control(env, episodes=episodes, gamma=gamma, alpha=alpha, explorer=explorer, rng=rng,
                           lambda_=lambda_, trace=trace, watkins=False)


def watkins_q_lambda(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate, explorer: Explorer,
                     rng: np.random.Generator, lambda_: float = 0.8, trace: str = "replacing") -> LearningResult:
    """Watkins' Q(lambda): off-policy towards greedy, traces cut after an exploratory action."""
    return _lambda_control(env, episodes=episodes, gamma=gamma, alpha=alpha, explorer=explorer, rng=rng,
                           lambda_=lambda_, trace=trace, watkins=True)
