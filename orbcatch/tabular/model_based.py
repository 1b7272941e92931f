"""Certainty-equivalence learning: estimate the model from counts, then plan on it (lecture 002).

"One solution is to estimate P_sa(s') based on interactions within the environment":
``P_sa(s') = #(a taken in s and got to s') / #(a taken in s)``; rewards are the mean observed
reward of each (s, a, s'). The estimate is then solved with value iteration as if it were true.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from orbcatch.tabular.dp_vectorised import value_iteration_vectorised
from orbcatch.tabular.exploration import Explorer
from orbcatch.tabular.learning import LearningResult, first_reset, table_sizes
from orbcatch.tabular.mdp import MDP


class ModelEstimate:
    """Transition counts ``N(s, a, s')``, reward sums and the states seen to end an episode."""

    def __init__(self, n_states: int, n_actions: int) -> None:
        self.counts = np.zeros((n_states, n_actions, n_states))
        self.reward_sum = np.zeros((n_states, n_actions, n_states))
        self.ended = np.zeros(n_states, bool)

    def add(self, s: int, a: int, r: float, s_next: int, terminated: bool) -> None:
        self.counts[s, a, s_next] += 1
        self.reward_sum[s, a, s_next] += r
        self.ended[s_next] |= terminated

    def mdp(self, gamma: float) -> MDP:
        """The maximum-likelihood MDP. An (s, a) never tried is taken to stay in s with reward 0;
        a state where an episode ended is terminal (absorbing, value 0)."""
        n = self.counts.sum(axis=-1, keepdims=True)  # (S, A, 1): # a taken in s
        S = self.counts.shape[0]
        stay = np.broadcast_to(np.eye(S)[:, None, :], self.counts.shape)
        P = np.where(n > 0, self.counts / np.maximum(n, 1), stay)
        R = np.where(self.counts > 0, self.reward_sum / np.maximum(self.counts, 1), 0.0)
        P[self.ended], R[self.ended] = stay[self.ended], 0.0
        return MDP(P, R, gamma, self.ended.copy(), name="certainty_equivalence")


def certainty_equivalence(env: gym.Env, *, episodes: int, gamma: float, explorer: Explorer,
                          rng: np.random.Generator, theta: float = 1e-6, replan_every: int = 1) -> LearningResult:
    """Act with ``explorer`` on the Q of the current plan, count, and re-plan every few episodes."""
    S, A = table_sizes(env)
    model = ModelEstimate(S, A)
    Q = np.zeros((S, A))
    result = LearningResult(Q.max(axis=1), Q)
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        done, ret, length = False, 0.0, 0
        while not done:
            a = explorer(Q[s], rng)
            s_next, r, terminated, truncated, _ = env.step(a)
            model.add(s, a, float(r), int(s_next), bool(terminated))
            s, done, ret, length = int(s_next), terminated or truncated, ret + r, length + 1
        result.log_episode(ret, length)
        if (episode + 1) % replan_every == 0 or episode == episodes - 1:
            estimate = model.mdp(gamma)
            plan = value_iteration_vectorised(estimate, theta, max_sweeps=10_000)
            Q = estimate.q_values(plan.values)
            result.updates += plan.backups
    result.q, result.values = Q, Q.max(axis=1)
    result.extras["model"] = model
    return result
