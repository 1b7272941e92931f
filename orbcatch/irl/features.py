"""State features phi(s) and feature expectations mu, the currency of apprenticeship learning and MaxEnt IRL.

The reward is linear in the features, ``R(s) = w . phi(s)`` (Abbeel & Ng 2004, eq. 1), so the value
of a policy is linear in its *feature expectations* (eq. 2-3)::

    mu(pi) = E[ sum_t gamma^t phi(s_t) | pi ]          E[sum_t gamma^t R(s_t) | pi] = w . mu(pi)

Two ways to get mu: from demonstrations, the empirical average over m trajectories
``mu_E = 1/m sum_i sum_t gamma^t phi(s_t^(i))`` (eq. 5); and, with the model known, exactly:
the discounted state occupancy ``d = rho_0^T (I - gamma P_pi)^-1`` times the feature matrix.
Terminal states have zero features (they are absorbing and pay nothing), so a trajectory that ends
early and one that idles in the terminal state have the same mu.
"""

from __future__ import annotations

import numpy as np

from orbcatch.irl.demonstrations import Demonstrations


def one_hot_features(n_states: int, terminal: np.ndarray) -> np.ndarray:
    """(S, S) identity with the terminal states' rows zeroed: ``R(s) = w_s``, one weight per cell."""
    phi = np.eye(n_states)
    phi[np.asarray(terminal, bool)] = 0.0
    return phi


def empirical_feature_expectations(demos: Demonstrations, phi: np.ndarray, gamma: float) -> np.ndarray:
    """``mu_E = 1/m sum_i sum_t gamma^t phi(s_t^(i))`` over every state of every trajectory, (K,)."""
    if len(demos) == 0:
        raise ValueError("feature expectations of no demonstrations are undefined")
    total = np.zeros(phi.shape[1])
    for states, _ in demos.trajectories:
        total += (gamma ** np.arange(len(states))) @ phi[states]  # (T,) @ (T, K)
    return total / len(demos)


def policy_matrix(P: np.ndarray, policy: np.ndarray) -> np.ndarray:
    """``P_pi[s, s'] = sum_a pi(a|s) P[s, a, s']`` for a deterministic (S,) or stochastic (S, A) policy."""
    policy = np.asarray(policy)
    if policy.ndim == 1:
        return P[np.arange(P.shape[0]), policy]
    return np.einsum("sa,sat->st", policy, P)


def discounted_occupancy(P: np.ndarray, policy: np.ndarray, start: np.ndarray, gamma: float) -> np.ndarray:
    """``d^T = rho_0^T (I - gamma P_pi)^-1`` = sum_t gamma^t Pr(s_t = s), (S,).  Needs gamma < 1, or a
    policy that reaches an absorbing state whose features are zero (then use :func:`occupancy_horizon`)."""
    P_pi = policy_matrix(P, policy)
    return np.linalg.solve((np.eye(len(start)) - gamma * P_pi).T, start)


def occupancy_horizon(P: np.ndarray, policy: np.ndarray, start: np.ndarray, gamma: float, horizon: int) -> np.ndarray:
    """``sum_{t=0}^{T} gamma^t Pr(s_t = s)`` by T forward steps ``Pr_{t+1} = Pr_t P_pi`` (any gamma), (S,)."""
    P_pi = policy_matrix(P, policy)
    d, p = np.zeros(len(start)), np.asarray(start, float)
    for t in range(horizon + 1):
        d += gamma ** t * p
        p = p @ P_pi
    return d


def feature_expectations(P: np.ndarray, policy: np.ndarray, start: np.ndarray, phi: np.ndarray,
                         gamma: float) -> np.ndarray:
    """mu(pi) from the known model: the discounted occupancy times the feature matrix, (K,)."""
    return discounted_occupancy(P, policy, start, gamma) @ phi
