"""The lectures' gridworlds as explicit MDPs, each with the layout used to print it.

* :func:`gridworld_4x4` — lecture 000 'Example: a small Gridworld' (Sutton & Barto Example 4.1).
* :func:`gridworld_4x3` — lecture 002's robot world (Russell & Norvig's 4x3 world, R(s) = -0.02).
* :func:`q_learning_gridworld` — lecture 000 'Example: GridWorld', r = 100 on entering the goal.
* ``large.py`` builds the same kind of world with a million states and more.

Actions are the slide's NORTH, EAST, SOUTH, WEST = 0, 1, 2, 3; row 0 is the top row.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orbcatch.tabular.mdp import MDP

MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))  # NORTH, EAST, SOUTH, WEST as (d_row, d_col)
ARROWS = ("↑", "→", "↓", "←")


@dataclass
class GridLayout:
    """Where each state sits on the grid, for printing and plotting.

    ``cell_state[r, c]`` is the state shown in that cell, -1 for a wall or an empty cell.
    ``labels`` overrides the text of some cells (e.g. '+1', 'G'); ``arrows[a]`` draws action a.
    """

    cell_state: np.ndarray
    arrows: tuple[str, ...] = ARROWS
    labels: dict[tuple[int, int], str] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, int]:
        return self.cell_state.shape

    def coords(self, n_states: int) -> np.ndarray:
        """(row, col) of each state, NaN for states off the grid, shape (S, 2)."""
        xy = np.full((n_states, 2), np.nan)
        for (r, c), s in np.ndenumerate(self.cell_state):
            if s >= 0:
                xy[s] = (r, c)
        return xy


def _step(rows: int, cols: int, walls: set[tuple[int, int]], r: int, c: int, a: int) -> tuple[int, int]:
    """The cell reached by moving in direction a; a move off the grid or into a wall stays put."""
    nr, nc = r + MOVES[a][0], c + MOVES[a][1]
    if not (0 <= nr < rows and 0 <= nc < cols) or (nr, nc) in walls:
        return r, c
    return nr, nc


def slip_outcomes(a: int, slip: float) -> list[tuple[int, float]]:
    """The intended direction with 1 - slip, each perpendicular one with slip / 2.

    ``slip = 0.2`` is the slides' P_SA ~ {0.8, 0.1, 0.1}; 0.01 gives {0.99, 0.005, 0.005}.
    """
    if not 0.0 <= slip <= 1.0:
        raise ValueError(f"slip = {slip!r}: must lie in [0, 1] (total probability of moving to either side)")
    return [(a, 1.0 - slip), ((a + 1) % 4, slip / 2), ((a + 3) % 4, slip / 2)]


def _deterministic_grid(rows: int, cols: int, terminals: list[int], reward) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P[s, a, s'] and R[s, a, s'] of a deterministic grid without walls: a move off the grid
    stays put, ``terminals`` are absorbing (reward 0), every other move pays ``reward(s')``."""
    S, A = rows * cols, 4
    P, R = np.zeros((S, A, S)), np.zeros((S, A, S))
    terminal = np.zeros(S, bool)
    terminal[terminals] = True
    for s in range(S):
        r, c = divmod(s, cols)
        for a in range(A):
            if terminal[s]:
                P[s, a, s] = 1.0
                continue
            nr, nc = _step(rows, cols, set(), r, c, a)
            s2 = nr * cols + nc
            P[s, a, s2] = 1.0
            R[s, a, s2] = reward(s2)
    return P, R, terminal


def gridworld_4x4(gamma: float = 1.0, step_reward: float = -1.0) -> tuple[MDP, GridLayout]:
    """Lecture 000's small gridworld: states 1..14, one terminal state shown twice (two corners),
    r = -1 on all transitions, moves off the grid leave the state unchanged, undiscounted.

    The two terminal corners are states 0 and 15 here (both absorbing, value 0).
    """
    rows = cols = 4
    S = rows * cols
    P, R, terminal = _deterministic_grid(rows, cols, [0, S - 1], lambda s2: step_reward)
    layout = GridLayout(np.arange(S).reshape(rows, cols), labels={(0, 0): "T", (3, 3): "T"})
    return MDP(P, R, gamma, terminal, name="gridworld_4x4"), layout


def gridworld_4x3(slip: float = 0.2, step_reward: float = -0.02, gamma: float = 0.99) -> tuple[MDP, GridLayout]:
    """Lecture 002's 4x3 world: a wall at the centre-left, exits +1 (top right) and -1 below it,
    R(s) = ``step_reward`` elsewhere, START bottom left; a move slips sideways with total
    probability ``slip``. Bellman equation of the slide: ``V(s) = R(s) + gamma max_a sum P_sa(s') V(s')``.

    The exit cells collect their +1 / -1 and then move to one absorbing 'exit' state (the last
    index), so V(+1 cell) = 1 and V(-1 cell) = -1 as the slide's tables print them.
    """
    rows, cols = 3, 4
    walls = {(1, 1)}
    exits = {(0, 3): 1.0, (1, 3): -1.0}
    cells = [(r, c) for r in range(rows) for c in range(cols) if (r, c) not in walls]
    index = {cell: i for i, cell in enumerate(cells)}
    S, A = len(cells) + 1, 4
    exit_state = S - 1
    P = np.zeros((S, A, S))
    R_s = np.zeros(S)
    for (r, c), s in index.items():
        R_s[s] = exits.get((r, c), step_reward)
        for a in range(A):
            if (r, c) in exits:
                P[s, a, exit_state] = 1.0
                continue
            for direction, p in slip_outcomes(a, slip):
                P[s, a, index[_step(rows, cols, walls, r, c, direction)]] += p
    P[exit_state, :, exit_state] = 1.0
    terminal = np.zeros(S, bool)
    terminal[exit_state] = True
    start = np.zeros(S)
    start[index[(2, 0)]] = 1.0
    cell_state = np.full((rows, cols), -1)
    for cell, s in index.items():
        cell_state[cell] = s
    layout = GridLayout(cell_state, labels={(0, 3): "+1", (1, 3): "-1", (1, 1): "wall"})
    mdp = MDP.from_state_rewards(P, R_s, gamma, terminal=terminal, start=start, name="gridworld_4x3")
    mdp.info.update(slip=slip, step_reward=step_reward, index=index)
    return mdp, layout


def q_learning_gridworld(rows: int = 4, cols: int = 4, gamma: float = 0.9, goal_reward: float = 100.0,
                         start: str = "random") -> tuple[MDP, GridLayout]:
    """Lecture 000's deterministic m x n gridworld for Q-learning: ``r(s, a) = 100`` if
    ``delta(s, a)`` is the goal state G (top right), else 0; G ends the episode.

    State ids are row-major from the top; the slide's names S_1 (bottom left) .. S_15 and G are in
    ``mdp.info['slide_names']``. ``start``: 'random' (any non-goal state) or 'corner' (S_1).
    """
    if start not in ("random", "corner"):
        raise ValueError(f"start = {start!r}: allowed values are 'random', 'corner'")
    S = rows * cols
    goal = cols - 1  # top right
    P, R, terminal = _deterministic_grid(rows, cols, [goal], lambda s2: goal_reward if s2 == goal else 0.0)
    start_dist = None
    if start == "corner":
        start_dist = np.zeros(S)
        start_dist[(rows - 1) * cols] = 1.0
    names = {}
    for s in range(S):
        r, c = divmod(s, cols)
        names[s] = "G" if s == goal else f"S{(rows - 1 - r) * cols + c + 1}"
    mdp = MDP(P, R, gamma, terminal, start_dist, name=f"q_learning_gridworld_{rows}x{cols}")
    mdp.info.update(goal=goal, slide_names=names)
    return mdp, GridLayout(np.arange(S).reshape(rows, cols), labels={(0, cols - 1): "G"})
