"""Legal plays: every distinct position the mover can reach with one roll of the dice.

The rules (as the World Backgammon rules state them):

* each die moves one checker that many points (a double is played four times);
* a checker may land on an empty point, on its own checkers, or on a single opposing checker (a
  *blot*), which is *hit* and put on the bar; never on two or more opposing checkers;
* a checker on the bar must enter (on point 25 - die) before any other checker moves;
* bearing off is allowed only once all 15 checkers are home (points 1..6): a die equal to a
  checker's point bears it off, a higher die bears off the highest checker only if no checker
  stands on a higher point;
* the mover must use as many dice as possible; if only one die can be used, the larger one
  when it can be played.

:func:`legal_plays` returns ``{resulting position: the checker moves}`` with one entry per
distinct resulting position (TD-Gammon chooses between positions, not between move orders), or
``{position: ()}`` when nothing can be played.  It is a breadth-first search over the dice with
the positions of each depth deduplicated, so a double's 4 moves cost what its distinct positions
cost, not 15^4 orders.
"""

from __future__ import annotations

from collections.abc import Iterator

from orbcatch.backgammon.board import BAR, Position

Move = tuple[int, int]  # (from point, to point): 25 = the bar, 0 = borne off


def single_moves(p: Position, die: int) -> Iterator[tuple[Move, Position]]:
    """Each legal move of one checker by ``die`` pips, with the position after it."""
    if p[BAR] > 0:  # enter from the bar first
        dst = BAR - die
        if p[dst] >= -1:
            yield (BAR, dst), _apply(p, BAR, dst)
        return
    sources = [i for i in range(24, 0, -1) if p[i] > 0]
    if not sources:  # all borne off
        return
    bearing_off = sources[0] <= 6  # the highest checker is home: all are
    for src in sources:
        dst = src - die
        if dst >= 1:
            if p[dst] >= -1:
                yield (src, dst), _apply(p, src, dst)
        elif bearing_off and (dst == 0 or src == sources[0]):  # exact, or a higher die from the highest point
            yield (src, 0), _apply(p, src, 0)


def _apply(p: Position, src: int, dst: int) -> Position:
    q = list(p)
    q[src] -= 1
    if dst >= 1:
        if q[dst] == -1:  # a hit: the opponent's blot goes to its bar
            q[dst] = 1
            q[0] += 1
        else:
            q[dst] += 1
    return tuple(q)


def legal_plays(p: Position, d1: int, d2: int) -> dict[Position, tuple[Move, ...]]:
    """``{position after the play: its moves}`` for the roll (d1, d2), every distinct result once."""
    if d1 == d2:
        frontier: dict[Position, tuple[Move, ...]] = {p: ()}
        for _ in range(4):
            deeper: dict[Position, tuple[Move, ...]] = {}
            for q, moves in frontier.items():
                for move, r in single_moves(q, d1):
                    if r not in deeper:
                        deeper[r] = moves + (move,)
            if not deeper:
                break  # as many dice as can be played
            frontier = deeper
        return frontier
    both: dict[Position, tuple[Move, ...]] = {}
    one: dict[int, dict[Position, tuple[Move, ...]]] = {d1: {}, d2: {}}
    for first, second in ((d1, d2), (d2, d1)):
        for move, q in single_moves(p, first):
            one[first].setdefault(q, (move,))
            for move2, r in single_moves(q, second):
                both.setdefault(r, (move, move2))
    if both:
        return both
    high, low = max(d1, d2), min(d1, d2)
    return one[high] or one[low] or {p: ()}
