"""The slides' three families of exploration strategies (lecture 000, "Ad-hoc Exploration-Strategies"):
"greedy strategies", "randomized strategies", "interval-based techniques".

* ``greedy``: ``argmax_a Q(s, a)``, ties at random -- with ``Q = 0`` everywhere at the start the ties
  are the only exploration.
* ``randomized``: epsilon-greedy, a uniformly random action with probability epsilon.
* ``interval``: Kaelbling's interval estimation (1993): act greedily on the *upper bound* of a
  confidence interval for each action's value, ``mean + z s / sqrt(n)`` over the ``n`` TD targets seen
  for ``(s, a)`` (sample standard deviation ``s``); an action tried fewer than twice has an unbounded
  interval and is tried first. Uncertain actions are explored, well-known bad ones are not.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from orbcatch.grasping.qtable import DynamicQTable, State

STRATEGIES = ("greedy", "randomized", "interval")


class IntervalEstimate:
    """Running mean and variance (Welford) of the TD targets of each (s, a)."""

    def __init__(self, z: float = 1.96) -> None:
        self.z = z
        self.stats: dict[tuple[State, int], list[float]] = defaultdict(lambda: [0, 0.0, 0.0])  # n, mean, M2

    def observe(self, s: State, a: int, target: float) -> None:
        n, mean, m2 = self.stats[(s, a)]
        n += 1
        delta = target - mean
        mean += delta / n
        self.stats[(s, a)] = [n, mean, m2 + delta * (target - mean)]

    def upper(self, s: State, a: int) -> float:
        n, mean, m2 = self.stats.get((s, a), (0, 0.0, 0.0))
        if n < 2:
            return np.inf
        return mean + self.z * np.sqrt(m2 / (n - 1) / n)


def choose(strategy: str, q: DynamicQTable, s: State, rng: np.random.Generator, epsilon: float = 0.1,
           interval: IntervalEstimate | None = None) -> int:
    """The action of ``strategy`` in ``s``."""
    if strategy == "greedy":
        return q.greedy(s, rng)
    if strategy == "randomized":
        return q.epsilon_greedy(s, epsilon, rng)
    if strategy == "interval" and interval is not None:
        bounds = np.array([interval.upper(s, a) for a in range(q.n_actions)])
        best = np.flatnonzero(bounds == bounds.max())
        return int(best[0] if len(best) == 1 else rng.choice(best))
    raise ValueError(f"exploration = {strategy!r}: allowed values are {', '.join(STRATEGIES)}")
