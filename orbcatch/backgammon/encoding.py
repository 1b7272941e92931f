"""Tesauro's raw board encoding: 198 input units (TD-Gammon 0.0; Tesauro 1992, 1995).

For each of the 24 points and each player, four units for the n checkers of that player there::

    [n >= 1, n >= 2, n >= 3, (n - 3) / 2 if n > 3 else 0]            24 x 4 x 2 = 192 units

then, per player, the checkers on the bar / 2 and the checkers borne off / 15 (4 units), and two
units for whose turn it is: 192 + 4 + 2 = 198.  The network's output is P(White wins), so the
encoding is always from White's side: positions seen by Black (the engine's positions are the
mover's view) are turned over first (point i -> 25 - i, signs and bars swapped).
The four units of a point are looked up in a table indexed by the signed count (-15..15).
"""

from __future__ import annotations

import numpy as np

from orbcatch.backgammon.board import CHECKERS, Position

N_INPUTS = 198
WHITE, BLACK = 0, 1


def _units(n: int) -> list[float]:
    return [float(n >= 1), float(n >= 2), float(n >= 3), (n - 3) / 2 if n > 3 else 0.0]


# UNITS[c + 15] = White's four units then Black's four, for a point with signed count c (+ White, - Black)
UNITS = np.array([_units(max(c, 0)) + _units(max(-c, 0)) for c in range(-CHECKERS, CHECKERS + 1)], np.float32)


def encode(positions: list[Position], seen_by: int, to_move: int) -> np.ndarray:
    """(n, 198) float32 inputs for positions seen by ``seen_by``, with ``to_move`` to play next."""
    X = np.asarray(positions, dtype=np.int64)  # (n, 26)
    if seen_by == BLACK:  # White's view: point i is Black's 25 - i, colours and bars swap
        X = -X[:, ::-1]
        X[:, 0], X[:, 25] = -X[:, 0], -X[:, 25]
    n = len(X)
    units = UNITS[X[:, 1:25] + CHECKERS]  # (n, 24, 8)
    out = np.empty((n, N_INPUTS), dtype=np.float32)
    out[:, :96] = units[:, :, :4].reshape(n, 96)
    out[:, 96:192] = units[:, :, 4:].reshape(n, 96)
    white_on = np.clip(X[:, 1:25], 0, None).sum(axis=1) + X[:, 25]
    black_on = np.clip(-X[:, 1:25], 0, None).sum(axis=1) + X[:, 0]
    out[:, 192] = X[:, 25] / 2  # White's bar
    out[:, 193] = X[:, 0] / 2  # Black's bar
    out[:, 194] = (CHECKERS - white_on) / CHECKERS
    out[:, 195] = (CHECKERS - black_on) / CHECKERS
    out[:, 196] = to_move == WHITE
    out[:, 197] = to_move == BLACK
    return out
