"""A generator of large gridworlds, built straight into successor lists (no dense P).

Lecture 000, 'Efficiency of DP': "In practice, the classical DP can be applied to problems with a
few million states." ``benchmarks/tabular_scale.py`` uses this world to find where our vectorised
value iteration stops being practical.

The world is lecture 000's Q-learning gridworld made big: ``rows x cols`` cells, the goal G in the top
right (entering it pays ``goal_reward`` and ends the episode), ``step_reward`` on every other move,
optional random obstacle cells, and lecture 002's slip (total probability ``slip`` of moving to
either side instead). Memory: ``A * K`` successor indices (int32) plus as many rewards (float32)
per state, K = 1 without slip and 3 with it.
"""

from __future__ import annotations

import numpy as np

from orbcatch.tabular.gridworlds import MOVES, GridLayout, slip_outcomes
from orbcatch.tabular.sparse import SparseMDP


def large_gridworld(rows: int, cols: int, *, slip: float = 0.0, step_reward: float = 0.0,
                    goal_reward: float = 100.0, gamma: float = 0.9, obstacle_fraction: float = 0.0,
                    seed: int = 0) -> tuple[SparseMDP, GridLayout]:
    """Build the ``rows * cols``-state gridworld described in the module docstring."""
    if rows < 1 or cols < 2:
        raise ValueError(f"rows x cols = {rows} x {cols}: need at least 1 x 2 cells")
    if not 0.0 <= obstacle_fraction < 1.0:
        raise ValueError(f"obstacle_fraction = {obstacle_fraction!r}: must lie in [0, 1)")
    outcomes = [slip_outcomes(a, slip) for a in range(4)]  # validates slip
    S, A = rows * cols, 4
    K = 1 if slip == 0.0 else 3
    goal = cols - 1
    rng = np.random.default_rng(seed)
    blocked = rng.random((rows, cols)) < obstacle_fraction
    blocked[0, cols - 1] = False  # the goal
    blocked[rows - 1, 0] = False  # the start corner
    r, c = np.divmod(np.arange(S, dtype=np.int64), cols)
    # the cell reached by each of the 4 directions, staying put at the border or an obstacle
    neighbour = np.empty((4, S), dtype=np.int32)
    for d, (dr, dc) in enumerate(MOVES):
        nr, nc = r + dr, c + dc
        inside = (nr >= 0) & (nr < rows) & (nc >= 0) & (nc < cols)
        nr, nc = np.where(inside, nr, r), np.where(inside, nc, c)
        stay = blocked[nr, nc]
        neighbour[d] = np.where(stay, r * cols + c, nr * cols + nc)
    slots = np.empty((K, S, A), dtype=np.int32)  # successor slot k of every (s, a), contiguous per k
    prob = np.empty((1, A, K))
    for a in range(A):
        for k, (direction, p) in enumerate(outcomes[a][:K]):
            slots[k, :, a] = neighbour[direction]
            prob[0, a, k] = p
    next_state = slots.transpose(1, 2, 0)  # (S, A, K) view
    reward = np.where(next_state == goal, goal_reward, step_reward).astype(np.float32)
    terminal = blocked.ravel().copy()
    terminal[goal] = True
    next_state[terminal] = np.flatnonzero(terminal)[:, None, None].astype(np.int32)
    reward[terminal] = 0.0
    start = np.zeros(S)
    start[(rows - 1) * cols] = 1.0
    mdp = SparseMDP(next_state, prob, reward, gamma, terminal, start, name=f"large_gridworld_{rows}x{cols}")
    mdp.info.update(goal=goal, blocked=blocked)
    cell_state = np.arange(S).reshape(rows, cols)
    cell_state[blocked] = -1
    return mdp, GridLayout(cell_state, labels={(0, cols - 1): "G"})
