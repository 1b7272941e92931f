"""Players, one game, and a match over fixed dice seeds.

A player is ``choose(position, colour, plays, rng) -> position``: it is shown the position (from its
own side), its colour and every legal resulting position, and picks one.  Three of them here:

* :func:`random_player` -- uniform over the distinct legal positions;
* :func:`heuristic_player` -- a pip-count racer that also likes hitting and blocking and dislikes
  leaving blots in reach (:func:`heuristic_score`);
* ``td_gammon.network_player(net)`` -- greedy on the learned P(White wins).

:func:`match` plays ``games`` games against an opponent, game k with the dice of seed ``seed + k``,
each seed twice with the colours swapped, so every comparison sees the same dice.  White moves
first with an ordinary roll (the opening's 'each player rolls one die' is not modelled).
"""

from __future__ import annotations

import random
from collections.abc import Callable

from orbcatch.backgammon.board import INITIAL, Position, flip, pip_counts, winner
from orbcatch.backgammon.encoding import BLACK, WHITE
from orbcatch.backgammon.moves import legal_plays

Player = Callable[[Position, int, list[Position], random.Random], Position]
MAX_PLIES = 10_000  # a game this long is counted as lost by both (never seen; a guard)


def random_player(position: Position, colour: int, plays: list[Position], rng: random.Random) -> Position:
    return plays[rng.randrange(len(plays))]


def heuristic_score(q: Position) -> float:
    """How good the position after our play is, from our side (we just moved; the opponent rolls next).

    race: the opponent's pips minus ours (a hit adds the hit checker's pips); blocking: +2 per
    point we hold with 2 or more checkers, +1 more in our home board; safety: -3 per blot of ours
    that an opposing checker (or one on the bar) could hit with a single die or two (1-12 pips away).
    """
    ours, theirs = pip_counts(q)
    score = float(theirs - ours)
    opponents = [0] * q[0] + [i for i in range(1, 25) if q[i] < 0]  # where opposing checkers are (bar = 0)
    for i in range(1, 25):
        if q[i] >= 2:
            score += 2.0 + (1.0 if i <= 6 else 0.0)
        elif q[i] == 1 and any(0 < i - j <= 12 for j in opponents):  # they move from low to high points
            score -= 3.0
    return score


def heuristic_player(position: Position, colour: int, plays: list[Position], rng: random.Random) -> Position:
    return max(plays, key=heuristic_score)


def play_game(white: Player, black: Player, dice: random.Random, choices: random.Random,
              start: Position = INITIAL) -> tuple[int | None, int]:
    """(the winning colour, plies); ``start`` is seen by White, who moves first."""
    p, colour = start, WHITE
    players = (white, black)
    for ply in range(1, MAX_PLIES + 1):
        plays = list(legal_plays(p, dice.randint(1, 6), dice.randint(1, 6)))
        q = plays[0] if len(plays) == 1 else players[colour](p, colour, plays, choices)
        if winner(q) == 1:
            return colour, ply
        p, colour = flip(q), BLACK if colour == WHITE else WHITE
    return None, MAX_PLIES


def match(player: Player, opponent: Player, games: int, seed: int, start: Position = INITIAL) -> dict[str, float]:
    """``player`` against ``opponent`` over ``games`` games (each seed twice, colours swapped)."""
    wins, plies = 0, 0
    for k in range(games):
        as_white = k % 2 == 0
        dice, choices = random.Random(seed + k // 2), random.Random(10_000_019 + seed + k)
        white, black = (player, opponent) if as_white else (opponent, player)
        won, n = play_game(white, black, dice, choices, start)
        wins += won == (WHITE if as_white else BLACK)
        plies += n
    return {"win_rate": wins / games, "games": games, "plies_per_game": plies / games}
