"""Asynchronous DP (slide 'Asynchronous Dynamic Programming', lecture 000).

"Asynchronous DP does not perform complete iterations ... Pick a random state and apply the
appropriate backup." Two ways to pick:

* ``order="random"``: in-place sweeps over the states in a fresh random order each sweep; the
  convergence test is the usual Delta < theta over one sweep.
* ``order="prioritized"``: prioritized sweeping (Moore & Atkeson 1993), the slide's "can states
  ... be selected intelligently? YES": always back up the state with the largest Bellman error
  ``|max_a Q(s, a) - V(s)|``, then re-score its predecessors; stop when no error reaches theta.
"""

from __future__ import annotations

import heapq

import numpy as np

from orbcatch.tabular.dp import DPResult
from orbcatch.tabular.mdp import MDP


def _backup(mdp: MDP, V: np.ndarray, s: int) -> float:
    """``max_a sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` for one state."""
    return float((mdp.expected_reward[s] + mdp.gamma * (mdp.P[s] @ V)).max())


def async_value_iteration(mdp: MDP, theta: float = 1e-8, *, order: str = "random",
                          rng: np.random.Generator | None = None, max_backups: int = 10_000_000) -> DPResult:
    """Value iteration with single-state backups in a random or prioritized order (see module doc)."""
    if order not in ("random", "prioritized"):
        raise ValueError(f"order = {order!r}: allowed values are 'random', 'prioritized'")
    rng = np.random.default_rng(0) if rng is None else rng
    V = np.zeros(mdp.n_states)
    live = np.flatnonzero(~mdp.terminal)
    deltas: list[float] = []
    backups = 0
    if order == "random":
        while backups < max_backups:
            delta = 0.0
            for s in rng.permutation(live):
                v = V[s]
                V[s] = _backup(mdp, V, s)
                delta = max(delta, abs(v - V[s]))
            backups += len(live)
            deltas.append(delta)
            if delta < theta:
                break
    else:
        predecessors = [np.flatnonzero(mdp.P[:, :, s].sum(axis=1) > 0) for s in range(mdp.n_states)]
        error = np.zeros(mdp.n_states)
        heap: list[tuple[float, int]] = []
        for s in live:
            error[s] = abs(_backup(mdp, V, s) - V[s])
            heapq.heappush(heap, (-error[s], int(s)))
        while heap and backups < max_backups:
            neg, s = heapq.heappop(heap)
            if -neg != error[s]:
                continue  # stale entry: the state was re-scored since
            if error[s] < theta:
                break  # the largest Bellman error left is below theta
            V[s] = _backup(mdp, V, s)
            error[s] = 0.0
            backups += 1
            deltas.append(float(-neg))
            for p in predecessors[s]:
                if mdp.terminal[p]:
                    continue
                error[p] = abs(_backup(mdp, V, p) - V[p])
                heapq.heappush(heap, (-error[p], int(p)))
    policy = mdp.q_values(V).argmax(axis=1)
    return DPResult(V, policy, len(deltas), deltas, backups)
