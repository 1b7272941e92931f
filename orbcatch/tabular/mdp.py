"""An explicit finite MDP (S, A, P, R, gamma), as defined on the slides.

Slide 002 ("Markov decision processes"): an MDP is (S, A, {P_sa}, gamma, R) with
``sum_s' P_sa(s') = 1`` and ``P_sa(s') >= 0``. Slide 001: terminal states are absorbing,
"modelled as T(s, a, s) = 1 (for all a) and R(s, a, s) = 0".

Here ``P[s, a, s']`` is the transition tensor and ``R[s, a, s']`` the reward received on that
transition, so every backup reads like the slides' ``sum_s' P^a_ss' [R^a_ss' + gamma V(s')]``.
Slide 002 writes the reward as R(s) instead ("V(s) = R(s) + gamma max_a sum P V"); that is the
special case ``R[s, a, s'] = R(s)``, built by :meth:`MDP.from_state_rewards`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

ATOL = 1e-8


def check_probabilities(P: np.ndarray, name: str = "P") -> None:
    """Raise one clear ValueError naming the first (s, a) whose row P[s, a, :] is not a distribution."""
    bad = (P < -ATOL) | (P > 1 + ATOL) | ~np.isfinite(P)
    if bad.any():
        s, a, s2 = map(int, np.argwhere(bad)[0])
        raise ValueError(f"{name}[s={s}, a={a}, s'={s2}] = {float(P[s, a, s2]):.6g}: probabilities must lie in [0, 1]")
    sums = P.sum(axis=-1)
    off = np.abs(sums - 1.0) > 1e-6
    if off.any():
        s, a = map(int, np.argwhere(off)[0])
        raise ValueError(f"{name}[s={s}, a={a}, :] sums to {sums[s, a]:.6g}; every row of {name} must sum to 1")


@dataclass
class MDP:
    """A finite MDP with dense arrays.

    Attributes:
        P: ``(S, A, S)`` transition probabilities ``P[s, a, s']``.
        R: ``(S, A, S)`` rewards ``R[s, a, s']`` received on the transition ``s -a-> s'``.
        gamma: discount factor in [0, 1] (1 only for episodic tasks, as the 4x4 gridworld).
        terminal: ``(S,)`` bool; terminal states must be absorbing with zero reward.
        start: ``(S,)`` distribution of the initial state (uniform over non-terminal by default).
        name: for printing.
    """

    P: np.ndarray
    R: np.ndarray
    gamma: float
    terminal: np.ndarray | None = None
    start: np.ndarray | None = None
    name: str = "mdp"
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.P = np.asarray(self.P, dtype=np.float64)
        if self.P.ndim != 3 or self.P.shape[0] != self.P.shape[2]:
            raise ValueError(f"P must have shape (S, A, S), got {self.P.shape}")
        S, A, _ = self.P.shape
        self.R = np.broadcast_to(np.asarray(self.R, dtype=np.float64), (S, A, S)).copy()
        if not 0.0 <= float(self.gamma) <= 1.0:
            raise ValueError(f"gamma = {self.gamma!r}: must lie in [0, 1]")
        self.gamma = float(self.gamma)
        check_probabilities(self.P)
        if not np.isfinite(self.R).all():
            raise ValueError("R contains a non-finite reward")
        self.terminal = np.zeros(S, bool) if self.terminal is None else np.asarray(self.terminal, bool)
        if self.terminal.shape != (S,):
            raise ValueError(f"terminal must have shape ({S},), got {self.terminal.shape}")
        for s in np.flatnonzero(self.terminal):
            if not np.allclose(self.P[s, :, s], 1.0) or np.any(self.R[s] != 0):
                raise ValueError(f"terminal state {s} must be absorbing: P[{s}, a, {s}] = 1 and R[{s}, a, :] = 0")
        if self.start is None:
            self.start = (~self.terminal).astype(np.float64)
            if self.start.sum() == 0:
                self.start[:] = 1.0
            self.start /= self.start.sum()
        self.start = np.asarray(self.start, dtype=np.float64)
        if self.start.shape != (S,) or np.any(self.start < 0) or abs(self.start.sum() - 1) > 1e-6:
            raise ValueError(f"start must be a distribution over the {S} states")

    @property
    def n_states(self) -> int:
        return self.P.shape[0]

    @property
    def n_actions(self) -> int:
        return self.P.shape[1]

    @property
    def expected_reward(self) -> np.ndarray:
        """``r(s, a) = sum_s' P[s, a, s'] R[s, a, s']``, shape (S, A)."""
        return np.einsum("sat,sat->sa", self.P, self.R)

    def expected_next_value(self, V: np.ndarray) -> np.ndarray:
        """``sum_s' P[s, a, s'] V(s')``, shape (S, A)."""
        return self.P @ V

    def q_values(self, V: np.ndarray) -> np.ndarray:
        """``Q(s, a) = sum_s' P^a_ss' [R^a_ss' + gamma V(s')]`` (slide 000, policy improvement), (S, A)."""
        return self.expected_reward + self.gamma * self.expected_next_value(V)

    @classmethod
    def from_state_rewards(cls, P: np.ndarray, R_s: np.ndarray, gamma: float, **kwargs: Any) -> MDP:
        """Slide 002's form: the reward R(s) is collected in s, whatever the action and successor."""
        P = np.asarray(P, dtype=np.float64)
        R = np.broadcast_to(np.asarray(R_s, dtype=np.float64)[:, None, None], P.shape)
        return cls(P, R, gamma, **kwargs)

    @classmethod
    def from_gymnasium(cls, env: Any, gamma: float = 0.99) -> MDP:
        """Read ``env.unwrapped.P`` of Gymnasium's toy-text envs (FrozenLake, Taxi, CliffWalking).

        Their ``P[s][a]`` is a list of ``(prob, s', reward, terminated)``. An episode ends on a
        ``terminated`` transition whatever ``s'`` is, so every such transition is routed into one
        extra absorbing state ``S`` (index ``n_states - 1``), keeping its reward. States entered
        only through such transitions (FrozenLake's holes and goal, CliffWalking's goal) are marked
        terminal too, so that their value reads 0 as in the books.
        """
        u = env.unwrapped
        table = u.P
        S, A = len(table), len(table[0])
        end = S
        P = np.zeros((S + 1, A, S + 1))
        R = np.zeros((S + 1, A, S + 1))
        done_into, plain_into = set(), set()
        for s in range(S):
            for a in range(A):
                for prob, s2, reward, done in table[s][a]:
                    s2 = int(s2)
                    target = end if done else s2
                    if prob > 0 and s2 != s:
                        (done_into if done else plain_into).add(s2)
                    # rewards of merged outcomes are probability-weighted so that r(s, a) is exact
                    total = P[s, a, target] + prob
                    if total > 0:
                        R[s, a, target] = (R[s, a, target] * P[s, a, target] + reward * prob) / total
                    P[s, a, target] = total
        terminal = np.zeros(S + 1, bool)
        terminal[end] = True
        for s in done_into - plain_into:
            terminal[s] = True
        for s in np.flatnonzero(terminal):
            P[s], R[s] = 0.0, 0.0
            P[s, :, s] = 1.0
        start = np.zeros(S + 1)
        isd = getattr(u, "initial_state_distrib", None)
        if isd is None:
            start[int(getattr(u, "start_state_index", 0))] = 1.0
        else:
            start[:S] = isd
        name = getattr(getattr(env, "spec", None), "id", None) or type(u).__name__
        return cls(P, R, gamma, terminal, start, name=name)
