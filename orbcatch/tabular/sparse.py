"""The same finite MDP in successor-list form, for state spaces too large for a dense P.

A dense ``P[s, a, s']`` of a 1,000,000-state gridworld would hold 4 * 10^12 numbers; a gridworld
state has at most 3 successors per action. So each (s, a) keeps K successor indices with their
probabilities and rewards: ``next_state[s, a, k]``, ``prob[s, a, k]``, ``reward[s, a, k]``. The
Bellman backup ``sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` becomes
``sum_k prob[s, a, k] * (reward[s, a, k] + gamma * V[next_state[s, a, k]])``: one gather and one sum.

``prob`` and ``reward`` may be given with broadcastable shapes (e.g. ``(1, A, K)`` when every
state slips alike), which is what keeps the memory at a few bytes per state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from orbcatch.tabular.mdp import MDP


@dataclass
class SparseMDP:
    """Finite MDP as successor lists; same interface as :class:`MDP` for the vectorised DP."""

    next_state: np.ndarray  # (S, A, K) int
    prob: np.ndarray  # broadcastable to (S, A, K)
    reward: np.ndarray  # broadcastable to (S, A, K)
    gamma: float
    terminal: np.ndarray | None = None
    start: np.ndarray | None = None
    name: str = "sparse_mdp"
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        S, A, K = self.next_state.shape
        if self.next_state.min() < 0 or self.next_state.max() >= S:
            raise ValueError(f"next_state must index the {S} states")
        self.prob = np.asarray(self.prob, dtype=np.float64)
        self.reward = np.asarray(self.reward)
        if not 0.0 <= float(self.gamma) <= 1.0:
            raise ValueError(f"gamma = {self.gamma!r}: must lie in [0, 1]")
        self.gamma = float(self.gamma)
        p = np.broadcast_to(self.prob, (max(self.prob.shape[0], 1), A, K))
        if np.any(p < 0) or np.any(p > 1):
            raise ValueError("prob must lie in [0, 1]")
        sums = p.sum(-1)
        off = np.abs(sums - 1) > 1e-6
        if off.any():
            s, a = map(int, np.argwhere(off)[0])
            raise ValueError(f"prob[s={s}, a={a}, :] sums to {sums[s, a]:.6g}; every row must sum to 1")
        self.terminal = np.zeros(S, bool) if self.terminal is None else np.asarray(self.terminal, bool)
        if self.start is None:
            self.start = (~self.terminal).astype(np.float64)
            self.start /= self.start.sum()
        self._expected_reward: np.ndarray | None = None

    @property
    def n_states(self) -> int:
        return self.next_state.shape[0]

    @property
    def n_actions(self) -> int:
        return self.next_state.shape[1]

    @property
    def expected_reward(self) -> np.ndarray:
        """``r(s, a) = sum_k prob * reward``, shape (S, A), computed once."""
        if self._expected_reward is None:
            r = (self.prob * self.reward).sum(-1)
            self._expected_reward = np.broadcast_to(r, self.next_state.shape[:2]).astype(np.float64)
        return self._expected_reward

    def expected_next_value(self, V: np.ndarray) -> np.ndarray:
        """``sum_s' P[s, a, s'] V(s')`` as a gather over the successor lists, shape (S, A).

        One successor slot k at a time: ``V[next_state[..., k]]`` is an (S, A) gather, and when
        ``next_state`` is a view of a ``(K, S, A)`` array (as ``large_gridworld`` builds it) each
        slot is contiguous, about twice as fast as gathering the whole (S, A, K) block at once.
        """
        K = self.next_state.shape[-1]
        total = V[self.next_state[..., 0]]  # (S, A)
        if K == 1:
            return total  # a single successor has probability 1
        total *= self.prob[..., 0]
        for k in range(1, K):
            term = V[self.next_state[..., k]]
            term *= self.prob[..., k]
            total += term
        return total

    def q_values(self, V: np.ndarray) -> np.ndarray:
        return self.expected_reward + self.gamma * self.expected_next_value(V)

    def nbytes(self) -> int:
        return sum(a.nbytes for a in (self.next_state, self.prob, self.reward, self.expected_reward))


def to_sparse(mdp: MDP) -> SparseMDP:
    """Successor lists of a dense MDP; K is the largest number of successors of any (s, a)."""
    S, A, _ = mdp.P.shape
    K = max(1, int((mdp.P > 0).sum(-1).max()))
    order = np.argsort(mdp.P <= 0, axis=-1, kind="stable")[..., :K]  # nonzero successors first
    prob = np.take_along_axis(mdp.P, order, -1)
    reward = np.take_along_axis(mdp.R, order, -1)
    return SparseMDP(order.astype(np.int64), prob, reward, mdp.gamma, mdp.terminal.copy(),
                     mdp.start.copy(), mdp.name, dict(mdp.info))
