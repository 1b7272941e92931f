"""Backgammon positions, always seen from the side of the player to move (the *mover*).

A position is a tuple of 26 ints::

    p[0]       the opponent's checkers on the bar (>= 0)
    p[1..24]   point i: +n mover's checkers, -n opponent's checkers (a point holds one colour)
    p[25]      the mover's checkers on the bar (>= 0)

The mover travels from point 24 down to point 1 and bears off below 1; the home board is 1..6,
and a checker on the bar enters on point 25 - die.  The opponent travels the other way (its
point i is our 25 - i), so :func:`flip` turns a position over for the next player.  Borne-off
checkers are what is missing from 15.  The opening position (the mover's 2 on 24, 5 on 13, 3 on
8, 5 on 6; the opponent's the same, mirrored) is :data:`INITIAL`.
"""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Integral

from orbcatch.errors import ConfigError

CHECKERS = 15
BAR, OPPONENT_BAR = 25, 0
Position = tuple[int, ...]


class IllegalPosition(ConfigError):
    """A position no game of backgammon can reach: the message names the rule it breaks."""


def _opening() -> Position:
    p = [0] * 26
    p[24], p[13], p[8], p[6] = 2, 5, 3, 5
    p[1], p[12], p[17], p[19] = -2, -5, -3, -5  # the opponent's 24, 13, 8, 6
    return tuple(p)


INITIAL: Position = _opening()


def flip(p: Position) -> Position:
    """The same position seen by the other player: point i becomes 25 - i, colours swap, bars swap."""
    return (p[25],) + tuple(-p[25 - i] for i in range(1, 25)) + (p[0],)


def borne_off(p: Position) -> tuple[int, int]:
    """(mover's, opponent's) checkers borne off."""
    mover = p[25] + sum(x for x in p[1:25] if x > 0)
    opponent = p[0] - sum(x for x in p[1:25] if x < 0)
    return CHECKERS - mover, CHECKERS - opponent


def pip_counts(p: Position) -> tuple[int, int]:
    """(mover's, opponent's) pip counts: the pips each needs to bear everything off (bar = 25 pips)."""
    mover = 25 * p[25] + sum(i * p[i] for i in range(1, 25) if p[i] > 0)
    opponent = 25 * p[0] + sum((25 - i) * -p[i] for i in range(1, 25) if p[i] < 0)
    return mover, opponent


def validate(p: Sequence[int]) -> Position:
    """The position as a tuple, or :class:`IllegalPosition` naming what is wrong (one line)."""
    if len(p) != 26:
        raise IllegalPosition(f"position: {len(p)} entries; allowed: 26 integers (opponent's bar, points 1..24 "
                              "with + for the mover and - for the opponent, mover's bar)")
    if not all(isinstance(x, Integral) and not isinstance(x, bool) for x in p):
        raise IllegalPosition(f"position: {[x for x in p if not isinstance(x, Integral)][:3]} are not integers; "
                              "allowed: 26 integers (checker counts)")
    p = tuple(int(x) for x in p)
    if p[0] < 0 or p[25] < 0:
        raise IllegalPosition(f"position: bar counts {p[0]} (opponent) and {p[25]} (mover) must be >= 0")
    on_board = sum(x for x in p[1:25] if x > 0) + p[25], -sum(x for x in p[1:25] if x < 0) + p[0]
    for who, n in zip(("mover", "opponent"), on_board):
        if n > CHECKERS:
            raise IllegalPosition(f"position: the {who} has {n} checkers on the board and bar; allowed: at most "
                                  f"{CHECKERS} (the rest are borne off)")
    if borne_off(p) == (CHECKERS, CHECKERS):
        raise IllegalPosition("position: both sides have borne off all 15 checkers; allowed: at most one side")
    return p


def winner(p: Position) -> int | None:
    """+1 if the mover has borne off all 15, -1 if the opponent has, None while the game goes on."""
    mover, opponent = borne_off(p)
    return 1 if mover == CHECKERS else -1 if opponent == CHECKERS else None
