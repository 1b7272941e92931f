"""Choosing actions from a Q-table, and the learning-rate schedule.

Lecture 002: "Selection of the action can be done in an epsilon-greedy way"; lecture 001: "Often
epsilon-greedy or Boltzmann"; "if alpha becomes smaller with the number of times a state is
visited ... this method will converge".
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Explorer = Callable[[np.ndarray, np.random.Generator], int]


def greedy(q_row: np.ndarray, rng: np.random.Generator) -> int:
    """argmax_a Q(s, a), ties broken at random (with Q = 0 everywhere, argmax alone always picks 0)."""
    best = np.flatnonzero(q_row == q_row.max())
    return int(best[0] if len(best) == 1 else rng.choice(best))


def epsilon_greedy(epsilon: float) -> Explorer:
    """With probability epsilon a uniformly random action, otherwise the greedy one."""
    def act(q_row: np.ndarray, rng: np.random.Generator) -> int:
        if rng.random() < epsilon:
            return int(rng.integers(len(q_row)))
        return greedy(q_row, rng)
    return act


def boltzmann(temperature: float) -> Explorer:
    """``pi(a | s) = exp(Q(s, a) / T) / sum_b exp(Q(s, b) / T)``: better actions more often."""
    def act(q_row: np.ndarray, rng: np.random.Generator) -> int:
        z = (q_row - q_row.max()) / temperature
        p = np.exp(z)
        return int(rng.choice(len(q_row), p=p / p.sum()))
    return act


def make_explorer(kind: str = "epsilon_greedy", epsilon: float = 0.1, temperature: float = 1.0) -> Explorer:
    """The exploration named in the config: 'epsilon_greedy', 'boltzmann' or 'greedy'."""
    if kind == "epsilon_greedy":
        return epsilon_greedy(epsilon)
    if kind == "boltzmann":
        return boltzmann(temperature)
    if kind == "greedy":
        return greedy
    raise ValueError(f"exploration = {kind!r}: allowed values are 'epsilon_greedy', 'boltzmann', 'greedy'")


class LearningRate:
    """alpha constant, or decaying with the visits of the entry: ``alpha_n = alpha / n^omega``.

    ``omega`` in (0.5, 1] meets the Robbins-Monro conditions (sum alpha = inf, sum alpha^2 < inf)
    behind lecture 001's convergence remark; ``omega = 1`` with ``alpha = 1`` is the running mean.
    """

    def __init__(self, alpha: float, schedule: str = "constant", omega: float = 1.0) -> None:
        if schedule not in ("constant", "decaying"):
            raise ValueError(f"alpha_schedule = {schedule!r}: allowed values are 'constant', 'decaying'")
        self.alpha, self.schedule, self.omega = alpha, schedule, omega
        self.visits: dict[tuple, int] = {}

    def __call__(self, *key: int) -> float:
        if self.schedule == "constant":
            return self.alpha
        n = self.visits.get(key, 0) + 1
        self.visits[key] = n
        return self.alpha / n**self.omega
