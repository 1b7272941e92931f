"""Dynamic programming, written to be read next to the slides (lecture 000, after Sutton & Barto ch. 4).

Every function follows the slide's pseudocode line by line: explicit loops over states, actions and
successors, in-place sweeps (the new V(s) is used at once by the states after it), and the
``Delta < theta`` stopping test. ``dp_vectorised.py`` holds the same algorithms as array operations
for scale; the tests check that both give the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orbcatch.tabular.mdp import MDP


@dataclass
class DPResult:
    """What a DP run returns: the value table, the greedy policy, and how it got there."""

    values: np.ndarray  # (S,)
    policy: np.ndarray  # (S,) deterministic greedy action
    iterations: int  # sweeps (or policy-iteration steps)
    deltas: list[float] = field(default_factory=list)  # Delta of each sweep
    backups: int = 0  # single-state backups performed
    history: list[np.ndarray] = field(default_factory=list)  # V after each sweep, when asked


def uniform_random_policy(mdp: MDP) -> np.ndarray:
    """pi(s, a) = 1/|A|: the 'random policy' of the 4x4 gridworld slide, shape (S, A)."""
    return np.full((mdp.n_states, mdp.n_actions), 1.0 / mdp.n_actions)


def as_stochastic(policy: np.ndarray, n_actions: int) -> np.ndarray:
    """A deterministic policy (S,) as the matrix pi(s, a) (S, A); a matrix is returned as it is."""
    policy = np.asarray(policy)
    if policy.ndim == 2:
        return policy.astype(np.float64)
    return np.eye(n_actions)[policy.astype(int)]


def backup_value(mdp: MDP, V: np.ndarray, s: int, a: int) -> float:
    """``sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` for one (s, a)."""
    total = 0.0
    for s_next in np.flatnonzero(mdp.P[s, a]):  # the s' with P^a_ss' > 0; the others add nothing
        total += mdp.P[s, a, s_next] * (mdp.R[s, a, s_next] + mdp.gamma * V[s_next])
    return total


def policy_evaluation(mdp: MDP, policy: np.ndarray, theta: float = 1e-8, *, in_place: bool = True,
                      max_sweeps: int = 100_000, keep_history: bool = False) -> DPResult:
    """Iterative policy evaluation (slide 'Iterative Policy Evaluation').

    ``V(s) <- sum_a pi(s, a) sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` for every s, until Delta < theta.
    ``in_place=False`` is the two-array form ``V_{k+1}`` from ``V_k`` of the slide 'Policy
    Evaluation (2)', the one whose V_k Sutton & Barto's Figure 4.1 prints; ``max_sweeps=k`` stops
    after k sweeps.
    """
    pi = as_stochastic(policy, mdp.n_actions)
    V = np.zeros(mdp.n_states)  # Initialize V(s) = 0 for all s in S+
    deltas, history = [], []
    for _sweep in range(max_sweeps):  # Repeat
        delta = 0.0  # Delta <- 0
        V_old = V if in_place else V.copy()
        for s in range(mdp.n_states):  # for every s in S (terminal states keep V = 0)
            if mdp.terminal[s]:
                continue
            v = V[s]  # v <- V(s)
            V[s] = sum(pi[s, a] * backup_value(mdp, V_old, s, a) for a in range(mdp.n_actions))
            delta = max(delta, abs(v - V[s]))  # Delta <- max(Delta, |v - V(s)|)
        deltas.append(delta)
        if keep_history:
            history.append(V.copy())
        if delta < theta:  # until Delta < theta
            break
    return DPResult(V, greedy_policy(mdp, V), len(deltas), deltas, len(deltas) * mdp.n_states, history)


def greedy_policy(mdp: MDP, V: np.ndarray) -> np.ndarray:
    """``pi'(s) = argmax_a sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` (slide 'Policy Improvement (1)')."""
    policy = np.zeros(mdp.n_states, dtype=np.int64)
    for s in range(mdp.n_states):
        q = [backup_value(mdp, V, s, a) for a in range(mdp.n_actions)]
        policy[s] = int(np.argmax(q))
    return policy


def policy_improvement(mdp: MDP, V: np.ndarray, policy: np.ndarray, tol: float = 1e-12) -> tuple[np.ndarray, bool]:
    """Step 3 of 'Policy Iteration (4)': greedify pi w.r.t. V and report whether it was stable.

    An action only replaces b = pi(s) when it is better by more than ``tol`` (the slide's
    'better if and only if Q(s, a) > V(s)'); otherwise ties between equally good actions would
    flip forever and the loop never see ``policy-stable``.
    """
    policy = policy.copy()
    stable = True  # policy-stable <- true
    for s in range(mdp.n_states):  # for every s in S
        b = policy[s]  # b <- pi(s)
        q = np.array([backup_value(mdp, V, s, a) for a in range(mdp.n_actions)])
        if q.max() > q[b] + tol:
            policy[s] = int(np.argmax(q))  # pi(s) <- argmax_a sum_s' P [R + gamma V(s')]
        if b != policy[s]:
            stable = False  # if b != pi(s) then policy-stable <- false
    return policy, stable


def policy_iteration(mdp: MDP, theta: float = 1e-8, *, policy: np.ndarray | None = None,
                     max_iterations: int = 1000) -> DPResult:
    """Policy iteration (slides 'Policy Iteration (3)', '(4)'): evaluate, improve, until stable.

    ``pi_0 -PE-> V^pi_0 -PI-> pi_1 -PE-> ... -PI-> pi* -PE-> V*``. Evaluation is the in-place
    iterative one of step 2 (``policy_iteration_vectorised`` offers the exact linear solve).
    """
    policy = np.zeros(mdp.n_states, dtype=np.int64) if policy is None else np.asarray(policy).copy()
    backups = 0
    for iteration in range(1, max_iterations + 1):
        evaluation = policy_evaluation(mdp, policy, theta)  # 2. policy evaluation
        backups += evaluation.backups
        policy, stable = policy_improvement(mdp, evaluation.values, policy)  # 3. policy improvement
        if stable:  # if policy-stable then stop, else go to 2
            break
    return DPResult(evaluation.values, policy, iteration, evaluation.deltas, backups)


def value_iteration(mdp: MDP, theta: float = 1e-8, *, max_sweeps: int = 100_000) -> DPResult:
    """Value iteration (slide 'Value Iteration'): the full backup with a max, swept in place.

    ``V(s) <- max_a sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` until Delta < theta; output
    ``pi(s) = argmax_a sum_s' P^a_ss' [R^a_ss' + gamma V(s')]``.
    """
    V = np.zeros(mdp.n_states)  # Initialize V arbitrarily, e.g. V(s) = 0 for all s in S+
    deltas = []
    for _sweep in range(max_sweeps):  # repeat
        delta = 0.0  # Delta <- 0
        for s in range(mdp.n_states):  # for every s in S
            if mdp.terminal[s]:
                continue
            v = V[s]  # v <- V(s)
            V[s] = max(backup_value(mdp, V, s, a) for a in range(mdp.n_actions))
            delta = max(delta, abs(v - V[s]))  # Delta <- max(Delta, |v - V(s)|)
        deltas.append(delta)
        if delta < theta:  # until Delta < theta
            break
    return DPResult(V, greedy_policy(mdp, V), len(deltas), deltas, len(deltas) * mdp.n_states)
