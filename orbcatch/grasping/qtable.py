"""A Q-table built dynamically (lecture 000, "Learning Strategy": "Q-table built dynamically; states
are only included if they occur").

The grasp search's state space (every hand pose relative to the object, every spread, tried or
not) is too large to allocate, and most of it is never seen, so ``Q`` is a dict of dicts: a state
enters with all actions at ``initial`` on its first visit, and an action can leave it again
(the automatic value cutoff, ``avc.py``). ``size`` -- the number of (s, a) entries -- is the slides'
"memory usage".
"""

from __future__ import annotations

from collections.abc import Hashable

import numpy as np

State = Hashable


class DynamicQTable:
    """``Q[s][a]``: rows created on first visit, entries removable."""

    def __init__(self, n_actions: int, initial: float = 0.0) -> None:
        self.n_actions, self.initial = n_actions, initial
        self.q: dict[State, dict[int, float]] = {}
        self.removed = 0

    def row(self, s: State) -> dict[int, float]:
        """The available actions of ``s`` and their values (the state enters the table here)."""
        row = self.q.get(s)
        if row is None:
            row = self.q[s] = {a: self.initial for a in range(self.n_actions)}
        return row

    def value(self, s: State, a: int) -> float:
        return self.row(s).get(a, 0.0)

    def has(self, s: State, a: int) -> bool:
        return a in self.row(s)

    def remove(self, s: State, a: int) -> None:
        if self.row(s).pop(a, None) is not None:
            self.removed += 1

    def max_value(self, s: State) -> float:
        row = self.row(s)
        return max(row.values()) if row else 0.0

    def greedy(self, s: State, rng: np.random.Generator) -> int:
        """argmax over the available actions, ties at random (all actions gone: a random one)."""
        row = self.row(s)
        if not row:
            return int(rng.integers(self.n_actions))
        best = max(row.values())
        ties = [a for a, v in row.items() if v == best]
        return ties[0] if len(ties) == 1 else int(ties[int(rng.integers(len(ties)))])

    def epsilon_greedy(self, s: State, epsilon: float, rng: np.random.Generator) -> int:
        """Slides: "epsilon-greedy (highest rated, with probability epsilon random)", among the available actions."""
        row = self.row(s)
        if row and rng.random() < epsilon:
            actions = list(row)
            return actions[int(rng.integers(len(actions)))]
        return self.greedy(s, rng)

    @property
    def n_states(self) -> int:
        return len(self.q)

    @property
    def size(self) -> int:
        """(s, a) entries held: the memory used."""
        return sum(len(row) for row in self.q.values())
