"""The backgammon rules engine: hand-checked positions and move counts, a brute-force cross-check,
illegal positions refused in one line."""

from __future__ import annotations

import random

import pytest

from orbcatch.backgammon.board import INITIAL, IllegalPosition, borne_off, flip, pip_counts, validate, winner
from orbcatch.backgammon.moves import legal_plays


def position(mover: dict[int, int], opponent: dict[int, int], bar: int = 0, opponent_bar: int = 0) -> tuple:
    p = [0] * 26
    for point, n in mover.items():
        p[point] = n
    for point, n in opponent.items():
        p[point] = -n
    p[25], p[0] = bar, opponent_bar
    return validate(p)


FAR = {19: 4, 20: 5, 21: 4}  # 13 opposing checkers out of the way (its home board is our 19..24)


def test_the_opening_position():
    assert pip_counts(INITIAL) == (167, 167) and borne_off(INITIAL) == (0, 0)
    assert flip(INITIAL) == INITIAL and flip(flip(INITIAL)) == INITIAL


def test_opening_6_5_has_the_7_plays_counted_by_hand():
    # 24/13, 13/2, 24/18 13/8, 24/18 8/3, 13/7 13/8, 13/7 8/3, 8/2 8/3 (13/8 8/2 is 13/2 again)
    plays = legal_plays(INITIAL, 6, 5)
    assert len(plays) == 7
    after_run = position({13: 6, 8: 3, 6: 5, 24: 1}, {1: 2, 12: 5, 17: 3, 19: 5})
    assert after_run in plays  # 24/13


def test_a_closed_board_keeps_the_bar_checker_out():
    p = position({6: 14}, {19: 2, 20: 2, 21: 2, 22: 2, 23: 2, 24: 2}, bar=1)
    assert legal_plays(p, 6, 3) == {p: ()}


def test_enter_from_the_bar_first():
    """Only 24 is open (die 1); the 2 then cannot go 24/22 (held), so it must be 6/4."""
    p = position({6: 14}, {19: 2, 20: 2, 21: 2, 22: 2, 23: 2}, bar=1)
    assert legal_plays(p, 1, 2) == {position({24: 1, 6: 13, 4: 1}, {19: 2, 20: 2, 21: 2, 22: 2, 23: 2}):
                                    ((25, 24), (6, 4))}


def test_hitting_a_blot_puts_it_on_the_bar():
    p = position({10: 1, 6: 14}, {7: 1, **FAR})
    hits = [q for q in legal_plays(p, 3, 4) if q[0] == 1]
    assert position({7: 1, 6: 13, 2: 1}, FAR, opponent_bar=1) in hits  # 10/7* 6/2
    assert position({3: 1, 6: 14}, FAR, opponent_bar=1) in hits  # 10/7*/3: hit and run
    assert position({6: 15}, {7: 1, **FAR}) in legal_plays(p, 3, 1)  # 10/7 is not forced: 10/6 passes it


def test_bearing_off_with_a_higher_die_takes_the_highest_checker():
    """Checkers on 5 and 3, roll 6-1: 6 bears off the 5 then 3/2, or 5/4 then the 6 bears off the 4."""
    p = position({5: 1, 3: 1}, FAR)
    assert set(legal_plays(p, 6, 1)) == {position({2: 1}, FAR), position({3: 1}, FAR)}


def test_bearing_off_needs_every_checker_home():
    """Checkers on 7 and 2, roll 2-1: 7/4, 7/5 2/1, or 7/6 and then (all home) 2/off; never 2/off first."""
    p = position({7: 1, 2: 1}, FAR)
    assert set(legal_plays(p, 2, 1)) == {position({4: 1, 2: 1}, FAR), position({5: 1, 1: 1}, FAR),
                                         position({6: 1}, FAR)}


def test_the_larger_die_when_only_one_can_be_played():
    """A lone checker on 13, the opponent holds 2: 13/7 (6) or 13/8 (5), never both: the 6 it is."""
    p = position({13: 1}, {2: 2, **FAR})
    assert legal_plays(p, 6, 5) == {position({7: 1}, {2: 2, **FAR}): ((13, 7),)}


def test_a_double_plays_as_many_moves_as_it_can():
    p = position({24: 1}, {12: 2, 1: 13})  # 24/18, then 18/12 is held: one of the four 6s
    assert legal_plays(p, 6, 6) == {position({18: 1}, {12: 2, 1: 13}): ((24, 18),)}
    two = position({24: 2}, {12: 2, 1: 13})
    assert set(legal_plays(two, 6, 6)) == {position({18: 2}, {12: 2, 1: 13})}


def test_winner_and_flip():
    done = position({}, FAR)
    assert winner(done) == 1 and winner(flip(done)) == -1 and winner(INITIAL) is None


# --- an independent, slow reference: every ordering of the dice, every checker, no deduplication ---

def reference_moves(p: tuple, die: int) -> list[tuple]:
    out = []
    for src in range(25, 0, -1):
        if p[src] <= 0 or (p[25] > 0 and src != 25):
            continue
        dst = 25 - die if src == 25 else src - die
        q = list(p)
        q[src] -= 1
        if dst >= 1:
            if p[dst] < -1:
                continue
            if p[dst] == -1:
                q[dst], q[0] = 1, q[0] + 1
            else:
                q[dst] += 1
        else:
            if p[25] > 0 or any(p[i] > 0 for i in range(7, 25)):
                continue
            if dst < 0 and any(p[i] > 0 for i in range(src + 1, 7)):
                continue
        out.append(tuple(q))
    return out


def reference_plays(p: tuple, d1: int, d2: int) -> set[tuple]:
    results = []  # (position, dice used, the first die)

    def extend(q: tuple, dice: list[int], used: int, first: int | None) -> None:
        nexts = reference_moves(q, dice[0]) if dice else []
        if not nexts:
            results.append((q, used, first))
        for r in nexts:
            extend(r, dice[1:], used + 1, dice[0] if first is None else first)

    for order in ([d1] * 4,) if d1 == d2 else ([d1, d2], [d2, d1]):
        extend(p, list(order), 0, None)
    most = max(used for _, used, _ in results)
    keep = [(q, first) for q, used, first in results if used == most]
    if most == 1 and d1 != d2 and any(first == max(d1, d2) for _, first in keep):
        keep = [(q, first) for q, first in keep if first == max(d1, d2)]
    return {q for q, _ in keep}


def sample_positions(n: int, seed: int = 0) -> list[tuple]:
    """Positions met in random games: openings, contact, the bar, bear-offs."""
    rng, seen = random.Random(seed), []
    while len(seen) < n:
        p = INITIAL
        while winner(p) is None:
            q = rng.choice(list(legal_plays(p, rng.randint(1, 6), rng.randint(1, 6))))
            if rng.random() < 0.08:
                seen.append(q)
            if winner(q) == 1:
                break
            p = flip(q)
    return [flip(q) for q in seen[:n]]


def test_legal_plays_agree_with_a_brute_force_reference_on_sampled_positions():
    rolls = [(a, b) for a in range(1, 7) for b in range(a, 7)]
    positions = sample_positions(25)
    assert sum(p[25] > 0 for p in positions) >= 2 and any(all(x <= 0 for x in p[7:26]) for p in positions)
    for p in positions:
        for a, b in rolls:
            assert set(legal_plays(p, a, b)) == reference_plays(p, a, b), (p, a, b)


def test_opening_counts_match_the_reference():
    counts = {(a, b): len(legal_plays(INITIAL, a, b)) for a in range(1, 7) for b in range(a, 7)}
    assert counts == {(a, b): len(reference_plays(INITIAL, a, b)) for a, b in counts}
    assert counts[(5, 6)] == 7 and counts[(1, 3)] == 16


@pytest.mark.parametrize("bad, match", [
    ([0] * 25, "25 entries; allowed: 26 integers"),
    ([0] + [2] * 8 + [0] * 17, "the mover has 16 checkers"),
    ([3] + [-13] + [0] * 24, "the opponent has 16 checkers"),
    ([0] * 25 + [-1], "bar counts 0 .* and -1 .* must be >= 0"),
    ([0] * 26, "both sides have borne off all 15"),
    ([0.5] + [0] * 25, "are not integers"),
])
def test_illegal_positions_are_refused_in_one_line(bad, match):
    with pytest.raises(IllegalPosition, match=match) as err:
        validate(bad)
    assert "\n" not in str(err.value)
