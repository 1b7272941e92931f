"""A sum tree for prioritized experience replay (Schaul et al. 2016), vectorised in numpy.

Leaf ``i`` holds the priority ``p_i^alpha`` of slot ``i``; every inner node holds the sum
of its children, so the root is ``sum_i p_i^alpha`` and drawing ``i`` with probability
``P(i) = p_i^alpha / sum_k p_k^alpha`` is a walk from the root, ``log2(capacity)`` steps.
"""

from __future__ import annotations

import numpy as np


class SumTree:
    def __init__(self, capacity: int) -> None:
        self.size = 1 << max(1, int(np.ceil(np.log2(max(capacity, 2)))))  # leaves, a power of 2
        self.capacity = capacity
        self.nodes = np.zeros(2 * self.size, dtype=np.float64)  # nodes[1] is the root

    @property
    def total(self) -> float:
        return float(self.nodes[1])

    def leaves(self, idx: np.ndarray) -> np.ndarray:
        return self.nodes[self.size + np.asarray(idx)]

    def update(self, idx: np.ndarray, values: np.ndarray) -> None:
        """Set the leaves ``idx`` to ``values`` and recompute the sums above them."""
        node = self.size + np.asarray(idx, dtype=np.int64).ravel()
        if node.size == 0:
            return
        self.nodes[node] = np.asarray(values, dtype=np.float64).ravel()
        while node[0] > 1:  # all leaves share a depth, so the levels stay in step
            node = np.unique(node // 2)
            self.nodes[node] = self.nodes[2 * node] + self.nodes[2 * node + 1]

    def sample(self, batch_size: int, rng: np.random.Generator) -> np.ndarray:
        """Stratified draw: one leaf from each of ``batch_size`` equal slices of the total mass."""
        if self.total <= 0:
            raise ValueError("SumTree.sample: all priorities are zero (nothing to sample)")
        u = (np.arange(batch_size) + rng.random(batch_size)) * (self.total / batch_size)
        u = np.minimum(u, np.nextafter(self.total, 0))
        node = np.ones(batch_size, dtype=np.int64)
        while node[0] < self.size:
            left = 2 * node
            go_right = u >= self.nodes[left]
            u = np.where(go_right, u - self.nodes[left], u)
            node = left + go_right
        idx = node - self.size
        empty = self.nodes[node] <= 0  # floating-point edge: land on a zero leaf
        if empty.any():
            idx[empty] = self.sample(int(empty.sum()), rng)
        return idx
