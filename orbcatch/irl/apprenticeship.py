"""Apprenticeship learning by feature-expectation matching: the projection method (Abbeel & Ng 2004, section 3.1).

The reward is ``R(s) = w . phi(s)`` with ``||w||_2 <= 1`` unknown; a policy whose feature
expectations are close to the expert's, ``||mu(pi) - mu_E||_2 <= eps``, has a value within eps of
the expert's under *every* such reward (their eq. 6-7).  The projection method finds one:

1. pick any policy pi_0, compute ``mu_0 = mu(pi_0)``, set ``mu_bar_0 = mu_0``, i = 1;
2. ``w_i = mu_E - mu_bar_{i-1}``, ``t_i = ||w_i||_2``; stop if ``t_i <= eps``;
3. the RL step: pi_i = the optimal policy of R = w_i . phi (value iteration on the known model),
   ``mu_i = mu(pi_i)`` (exact, from the model);
4. project mu_E onto the line through mu_bar_{i-1} and mu_i::

       mu_bar_i = mu_bar_{i-1} + [(mu_i - mu_bar_{i-1}) . (mu_E - mu_bar_{i-1})]
                                 / [(mu_i - mu_bar_{i-1}) . (mu_i - mu_bar_{i-1})] (mu_i - mu_bar_{i-1})

   and go to 2.

The result is a set of policies whose convex mixture matches mu_E; as the paper suggests, we
return the one whose mu is closest to mu_E, and the reward w_i that made it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orbcatch.irl.features import feature_expectations
from orbcatch.irl.planning import optimal_policy
from orbcatch.tabular.mdp import MDP


@dataclass
class ProjectionResult:
    reward: np.ndarray  # (S,) w . phi(s) of the returned policy's iteration
    weights: np.ndarray  # (K,) w
    policy: np.ndarray  # (S,) the found policy whose mu is closest to mu_E
    margins: list[float] = field(default_factory=list)  # t_i per iteration (falls to eps)
    distances: list[float] = field(default_factory=list)  # ||mu(pi_i) - mu_E|| per iteration
    iterations: int = 0


def project(mu_bar: np.ndarray, mu: np.ndarray, mu_expert: np.ndarray) -> np.ndarray:
    """Step 4: the orthogonal projection of mu_E onto the line through mu_bar and mu."""
    direction = mu - mu_bar
    norm2 = float(direction @ direction)
    if norm2 == 0.0:
        return mu_bar
    return mu_bar + (direction @ (mu_expert - mu_bar)) / norm2 * direction


def projection_method(mdp: MDP, phi: np.ndarray, mu_expert: np.ndarray, *, epsilon: float = 1e-3,
                      max_iterations: int = 100, start_policy: np.ndarray | None = None) -> ProjectionResult:
    """Abbeel & Ng's projection algorithm on the known model ``mdp`` with features ``phi`` (S, K)."""
    gamma = mdp.gamma
    policy = np.zeros(mdp.n_states, np.int64) if start_policy is None else np.asarray(start_policy)
    mu = feature_expectations(mdp.P, policy, mdp.start, phi, gamma)
    mu_bar = mu
    best = (float(np.linalg.norm(mu - mu_expert)), policy, np.zeros(phi.shape[1]))
    result = ProjectionResult(best[2] @ phi.T, best[2], policy, distances=[best[0]])
    for i in range(1, max_iterations + 1):
        w = mu_expert - mu_bar  # step 2
        t = float(np.linalg.norm(w))
        result.margins.append(t)
        result.iterations = i
        if t <= epsilon:
            break
        policy = optimal_policy(mdp, phi @ w)  # step 3, the RL step
        mu = feature_expectations(mdp.P, policy, mdp.start, phi, gamma)
        distance = float(np.linalg.norm(mu - mu_expert))
        result.distances.append(distance)
        if distance < best[0]:
            best = (distance, policy, w)
        mu_bar = project(mu_bar, mu, mu_expert)  # step 4
    result.policy, result.weights = best[1], best[2]
    result.reward = phi @ best[2]
    return result
