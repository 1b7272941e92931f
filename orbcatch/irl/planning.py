"""The inner 'RL step' of every IRL method here: the optimal policy of a reward R(s) on the known model.

The tabular solvers of ``orbcatch.tabular`` do it: policy iteration (slide 002: "solve V := V^pi,
then pi(s) := argmax_a sum_s' P_sa(s') V(s')", exact linear solves; on these small worlds a
handful of solves instead of value iteration's thousands of sweeps at gamma = 0.99, the same
optimal policy), and exact policy evaluation measures any policy under the *true* reward -- the
yardstick of every table in docs/irl.md.
"""

from __future__ import annotations

import numpy as np

from orbcatch.tabular.dp_vectorised import policy_evaluation_exact, policy_iteration_vectorised
from orbcatch.tabular.mdp import MDP


def with_state_reward(mdp: MDP, reward: np.ndarray) -> MDP:
    """The same world (P, gamma, terminal, start) with the reward R(s) collected in s."""
    reward = np.where(mdp.terminal, 0.0, np.asarray(reward, float))
    return MDP.from_state_rewards(mdp.P, reward, mdp.gamma, terminal=mdp.terminal, start=mdp.start,
                                  name=f"{mdp.name}+R")


def optimal_policy(mdp: MDP, reward: np.ndarray | None = None) -> np.ndarray:
    """Policy iteration's optimal policy (S,) for ``reward`` (S,) (None: the world's own reward)."""
    world = mdp if reward is None else with_state_reward(mdp, reward)
    return policy_iteration_vectorised(world, exact=True).policy


def start_value(mdp: MDP, policy: np.ndarray) -> float:
    """``sum_s rho_0(s) V^pi(s)`` under the world's own (true) reward, by the exact linear solve."""
    return float(mdp.start @ policy_evaluation_exact(mdp, policy))
