"""Linear-programming IRL in a finite state space (Ng & Russell 2000, section 3).

With the model P known and the expert's policy pi* = a_1 known, pi* is optimal for a reward
R(s) exactly when (Theorem 3)::

    (P_a1 - P_a) (I - gamma P_a1)^-1 R  >=  0        for every action a != a_1   (row-wise)

R = 0 satisfies that, so among the rewards that do, the LP picks the one that makes a_1 *most*
clearly better than the second-best action in every state, with an L1 penalty lambda that
prefers simple (sparse) rewards and the bound |R(s)| <= R_max (their eq. 4)::

    maximise   sum_s  min_{a != a1(s)} [ (P_a1(s) - P_a(s)) (I - gamma P_a1)^-1 R ]  -  lambda ||R||_1
    subject to (P_a1 - P_a)(I - gamma P_a1)^-1 R >= 0,   |R(s)| <= R_max

As a linear program over x = [R (S), t (S), u (S)], with ``t_s`` the per-state minimum and
``u_s >= |R_s|``; solved by ``scipy.optimize.linprog`` (HiGHS).  With demonstrations the policy
is their most frequent action per visited state; unvisited states carry no constraint (their row
of P_a1 uses action 0) -- fewer demonstrations, fewer constraints.  Terminal states are absorbing
with R = 0 (the tabular MDP's rule).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog


@dataclass
class LPResult:
    reward: np.ndarray  # (S,) R(s)
    margins: np.ndarray  # (S,) t_s: how much better a1 is than the best other action (0 where unconstrained)
    status: str


def lp_irl(P: np.ndarray, policy: np.ndarray, gamma: float, *, penalty: float = 1.05, r_max: float = 1.0,
           margin: float = 0.0, constrained: np.ndarray | None = None,
           terminal: np.ndarray | None = None) -> LPResult:
    """Ng & Russell's LP for the state reward R (S,) that makes ``policy`` (S,) optimal under ``P`` (S, A, S).

    ``penalty`` is lambda of eq. 4 (their figures use 1.05); ``constrained`` (S,) bool marks the
    states whose action is known (default: all non-terminal ones).  ``margin`` = 0 is the paper's
    LP; ``margin`` > 0 asks ``gain . R >= margin`` wherever a differs from a1 in its successors,
    so that a1 is the *unique* best action (the strict form of Theorem 3): the paper's LP leaves
    ties (a state whose actions all score the same under R), and a greedy planner may break them
    against the expert.
    """
    S, A, _ = P.shape
    if not 0.0 <= gamma < 1.0:
        raise ValueError(f"gamma = {gamma}: LP IRL needs gamma < 1 ((I - gamma P_a1) must be invertible)")
    terminal = np.zeros(S, bool) if terminal is None else np.asarray(terminal, bool)
    constrained = ~terminal if constrained is None else np.asarray(constrained, bool) & ~terminal
    P_a1 = P[np.arange(S), policy]  # (S, S)
    inverse = np.linalg.inv(np.eye(S) - gamma * P_a1)  # (S, S)

    # x = [R, t, u]; linprog minimises c.x, so the objective is negated
    c = np.concatenate([np.zeros(S), -constrained.astype(float), penalty * np.ones(S)])
    rows, rhs = [], []
    zero = np.zeros(S)
    for s in np.flatnonzero(constrained):
        for a in range(A):
            if a == policy[s]:
                continue
            gain = (P_a1[s] - P[s, a]) @ inverse  # (S,): the advantage of a1 over a at s, linear in R
            e_s = np.eye(S)[s]
            rows.append(np.concatenate([-gain, e_s, zero]))  # t_s <= gain . R
            rhs.append(0.0)
            rows.append(np.concatenate([-gain, zero, zero]))  # gain . R >= 0 (or >= margin)
            rhs.append(-margin if np.abs(P_a1[s] - P[s, a]).max() > 1e-12 else 0.0)
    eye = np.eye(S)
    rows.extend(np.concatenate([eye, np.zeros((S, S)), -eye], axis=1))  # R - u <= 0
    rows.extend(np.concatenate([-eye, np.zeros((S, S)), -eye], axis=1))  # -R - u <= 0
    rhs.extend([0.0] * (2 * S))
    r_bounds = [(0.0, 0.0) if terminal[s] else (-r_max, r_max) for s in range(S)]
    t_bounds = [(None, None) if constrained[s] else (0.0, 0.0) for s in range(S)]
    bounds = r_bounds + t_bounds + [(0.0, r_max)] * S
    out = linprog(c, A_ub=np.asarray(rows), b_ub=np.asarray(rhs), bounds=bounds, method="highs")
    if out.status == 2:
        raise ValueError(f"LP IRL: no reward with |R| <= {r_max} makes the policy optimal by a margin of "
                         f"{margin} (the LP is infeasible)")
    if out.status != 0:
        raise RuntimeError(f"LP IRL: linprog did not solve the LP ({out.message})")
    return LPResult(out.x[:S], out.x[S:2 * S], out.message)
