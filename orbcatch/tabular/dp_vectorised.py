"""The DP algorithms of ``dp.py`` as array operations, for scale.

One sweep backs up all states at once from the previous table (the synchronous, two-array form
``V_{k+1}(s) <- max_a sum_s' P^a_ss' [R^a_ss' + gamma V_k(s')]``); it reaches the same fixed point
as the in-place sweeps of ``dp.py``. Works on the dense :class:`MDP` and on :class:`SparseMDP`
through their common ``q_values(V)``.

Also the exact policy evaluation of slide 001 ('solve the equations, e.g. Gaussian elimination'):
``V^pi = (I - gamma P^pi)^-1 r^pi`` over the non-terminal states.
"""

from __future__ import annotations

import numpy as np

from orbcatch.tabular.dp import DPResult, as_stochastic
from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.sparse import SparseMDP

AnyMDP = MDP | SparseMDP


def greedy_policy_vectorised(mdp: AnyMDP, V: np.ndarray) -> np.ndarray:
    """``argmax_a Q(s, a)`` for all states at once, shape (S,)."""
    return mdp.q_values(V).argmax(axis=1)


def policy_evaluation_vectorised(mdp: AnyMDP, policy: np.ndarray, theta: float = 1e-8, *,
                                 max_sweeps: int = 100_000) -> DPResult:
    """``V_{k+1} = sum_a pi(s, a) Q_k(s, a)`` for all s per sweep, until Delta < theta."""
    pi = as_stochastic(policy, mdp.n_actions)  # (S, A)
    V = np.zeros(mdp.n_states)
    deltas = []
    for _ in range(max_sweeps):
        V_new = (pi * mdp.q_values(V)).sum(axis=1)  # (S,)
        V_new[mdp.terminal] = 0.0
        deltas.append(float(np.abs(V_new - V).max()))
        V = V_new
        if deltas[-1] < theta:
            break
    return DPResult(V, greedy_policy_vectorised(mdp, V), len(deltas), deltas, len(deltas) * mdp.n_states)


def policy_evaluation_exact(mdp: MDP, policy: np.ndarray) -> np.ndarray:
    """Solve the |S| linear Bellman equations ``V = r^pi + gamma P^pi V`` (V = 0 on terminal states).

    Raises ValueError when the system is singular, i.e. gamma = 1 and the policy never ends the
    episode from some state (an improper policy has no finite value).
    """
    pi = as_stochastic(policy, mdp.n_actions)
    P_pi = np.einsum("sa,sat->st", pi, mdp.P)  # (S, S)
    r_pi = (pi * mdp.expected_reward).sum(axis=1)  # (S,)
    live = ~mdp.terminal
    A = np.eye(live.sum()) - mdp.gamma * P_pi[np.ix_(live, live)]
    V = np.zeros(mdp.n_states)
    try:
        V[live] = np.linalg.solve(A, r_pi[live])
    except np.linalg.LinAlgError:
        raise ValueError("policy evaluation: I - gamma P^pi is singular (gamma = 1 and the policy "
                         "never reaches a terminal state from some state)") from None
    if not np.isfinite(V).all() or (mdp.gamma == 1.0 and np.linalg.cond(A) > 1e12):
        raise ValueError("policy evaluation: I - gamma P^pi is singular (gamma = 1 and an improper policy)")
    return V


def policy_iteration_vectorised(mdp: AnyMDP, *, exact: bool = True, theta: float = 1e-8,
                                policy: np.ndarray | None = None, max_iterations: int = 1000) -> DPResult:
    """Slide 002's policy iteration: 'Solve V := V^pi', then ``pi(s) := argmax_a ...``, until no change.

    With ``exact=True`` the evaluation is the linear solve (dense MDPs only); otherwise synchronous
    sweeps, which also run on a :class:`SparseMDP`. A policy
    only changes where an action is better by more than 1e-12, so ties cannot cycle.
    """
    policy = np.zeros(mdp.n_states, dtype=np.int64) if policy is None else np.asarray(policy).copy()
    values_seen = []
    for iteration in range(1, max_iterations + 1):
        if exact:
            V = policy_evaluation_exact(mdp, policy)
        else:
            V = policy_evaluation_vectorised(mdp, policy, theta).values
        values_seen.append(V)
        Q = mdp.q_values(V)  # (S, A)
        current = Q[np.arange(mdp.n_states), policy]
        better = Q.max(axis=1) > current + 1e-12
        if not better.any():
            break
        policy = np.where(better, Q.argmax(axis=1), policy)
    return DPResult(V, policy, iteration, [], iteration * mdp.n_states, values_seen)


def value_iteration_vectorised(mdp: AnyMDP, theta: float = 1e-8, *, max_sweeps: int = 100_000,
                               V0: np.ndarray | None = None) -> DPResult:
    """``V_{k+1}(s) = max_a [r(s, a) + gamma sum_s' P^a_ss' V_k(s')]`` for all s; stop when Delta < theta."""
    V = np.zeros(mdp.n_states) if V0 is None else np.asarray(V0, dtype=np.float64).copy()
    terminal = np.flatnonzero(mdp.terminal)
    deltas = []
    for _ in range(max_sweeps):
        V_new = mdp.q_values(V).max(axis=1)  # (S,)
        V_new[terminal] = 0.0
        deltas.append(float(np.abs(V_new - V).max()))
        V = V_new
        if deltas[-1] < theta:
            break
    return DPResult(V, greedy_policy_vectorised(mdp, V), len(deltas), deltas, len(deltas) * mdp.n_states)
