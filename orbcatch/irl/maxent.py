"""Maximum-entropy IRL (Ziebart, Maas, Bagnell & Dey 2008), on the known model.

Paths are exponentially more likely the more reward they collect, ``P(zeta | theta) ~ exp(theta . f_zeta)``
with ``f_zeta = sum_{s in zeta} phi(s)`` (their eq. 1-4); the maximum-likelihood theta matches the
expert's feature counts, and the gradient of the log-likelihood is (eq. 6)::

    grad L(theta) = f_tilde - sum_s D_s phi(s)

``f_tilde`` the expert's average feature counts, ``D_s`` the expected state visitation frequency of
the maximum-entropy policy of the current reward, which Algorithm 1 computes in two passes over a
horizon of T steps (written here in logs, so that exp() cannot overflow):

* **backward pass** ("state and action partition functions")::

      log Z_{s, T-1} = r(s);  log Z_{a_ij, t} = r(s_i) + log sum_k P(s_k | s_i, a_j) Z_{s_k, t+1}
      log Z_{s_i, t} = log sum_j Z_{a_ij, t};     pi_t(a_j | s_i) = Z_{a_ij, t} / Z_{s_i, t}

  (terminal states are absorbing: Z = exp(r) = 1 there, no further choices);
* **forward pass** ("state frequencies"): ``D_{s, 0}`` = the demonstrations' start states,
  ``D_{s', t+1} = sum_{s, a} D_{s, t} pi_t(a | s) P(s' | s, a)``, and ``D_s = sum_t D_{s, t}``.

The 2008 backup takes log E_P[Z] over successors: on a stochastic world it trusts lucky
outcomes (a path's probability counts the dynamics' luck as the agent's choice).  The
causal-entropy form (Ziebart 2010, the ``imitation`` library's MCE IRL) takes E_P[log Z]
(``causal=True``).  They agree on deterministic worlds.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orbcatch.irl.demonstrations import Demonstrations
from orbcatch.tabular.mdp import MDP


@dataclass
class MaxEntResult:
    reward: np.ndarray  # (S,) r(s) = theta . phi(s)
    theta: np.ndarray  # (K,)
    gradient_norms: list[float] = field(default_factory=list)


def feature_counts(demos: Demonstrations, phi: np.ndarray, horizon: int) -> np.ndarray:
    """``f_tilde = 1/m sum_i sum_{t < T} phi(s_t^(i))``, undiscounted (their eq. 2), (K,)."""
    return np.mean([phi[states[:horizon]].sum(axis=0) for states, _ in demos.trajectories], axis=0)


def start_distribution(demos: Demonstrations) -> np.ndarray:
    """The demonstrations' first states as a distribution, (S,)."""
    start = np.bincount([int(states[0]) for states, _ in demos.trajectories], minlength=demos.n_states)
    return start / start.sum()


def backward_pass(mdp: MDP, reward: np.ndarray, horizon: int, causal: bool = False) -> np.ndarray:
    """The local action probabilities ``pi_t(a | s)`` for t = 0 .. T-2, (T-1, S, A).

    ``causal=False``: Algorithm 1 of the 2008 paper, ``log Z_a = r(s) + log sum_k P_k Z_k``;
    ``causal=True``: the causal-entropy backup (Ziebart 2010), ``log Z_a = r(s) + sum_k P_k log Z_k``
    (the soft Bellman backup; what the ``imitation`` library's MCE IRL computes).  The 2008 form
    shifts log Z by its maximum before exp(), so the product cannot overflow."""
    S, A = mdp.n_states, mdp.n_actions
    P = mdp.P.reshape(S * A, S)
    live = ~mdp.terminal
    log_Zs = np.where(live, reward, 0.0)  # t = T-1
    policies = np.empty((max(horizon - 1, 0), S, A))
    for t in range(horizon - 2, -1, -1):
        if causal:
            log_Za = reward[:, None] + (P @ log_Zs).reshape(S, A)  # (S, A)
        else:
            top = log_Zs.max()
            log_Za = reward[:, None] + np.log((P @ np.exp(log_Zs - top)).reshape(S, A)) + top
        top_a = log_Za.max(axis=1, keepdims=True)
        Za = np.exp(log_Za - top_a)  # (S, A), scaled per state
        Zs = Za.sum(axis=1)
        policies[t] = Za / Zs[:, None]
        log_Zs = np.where(live, np.log(Zs) + top_a[:, 0], 0.0)
    return policies


def forward_pass(mdp: MDP, policies: np.ndarray, start: np.ndarray) -> np.ndarray:
    """``D_s = sum_t D_{s, t}``, the expected visits of each state over the horizon, (S,)."""
    S, A = mdp.n_states, mdp.n_actions
    P = mdp.P.reshape(S * A, S)
    D_t, D = start.copy(), start.copy()
    for pi_t in policies:
        D_t = (D_t[:, None] * pi_t).reshape(-1) @ P  # sum_{s, a} D_{s,t} pi_t(a|s) P(s'|s, a)
        D += D_t
    return D


def maxent_irl(mdp: MDP, phi: np.ndarray, demos: Demonstrations, *, lr: float = 0.1, iterations: int = 200,
               horizon: int | None = None, causal: bool = False) -> MaxEntResult:
    """Gradient ascent on the log-likelihood of the demonstrations over a horizon of T states.

    ``horizon`` defaults to the longest demonstration.  A horizon longer than the demonstrations
    (the world's episode cut, say) pads each with its absorbing terminal state, which has zero
    features: then a reward that would keep the agent away from the terminal shows up as too
    many visits in D and is pushed down."""
    T = horizon or max(len(states) for states, _ in demos.trajectories)
    f_tilde = feature_counts(demos, phi, T)
    start = start_distribution(demos)
    theta = np.zeros(phi.shape[1])
    result = MaxEntResult(phi @ theta, theta)
    for _ in range(iterations):
        reward = phi @ theta
        D = forward_pass(mdp, backward_pass(mdp, reward, T, causal), start)
        grad = f_tilde - D @ phi  # eq. 6
        theta = theta + lr * grad
        result.gradient_norms.append(float(np.linalg.norm(grad)))
    result.theta, result.reward = theta, phi @ theta
    return result
