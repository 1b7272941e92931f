"""Automatic value cutoff (lecture 000, slides "Automatic Value Cutoff" and "(cont.)").

The problem: in grasp search every state is one action away from a terminal state (a grasp can
be executed at any time), so unstable grasps are tried again and again, the agent sticks in a local
minimum and not all grasps are found. The cutoff removes the grasp actions

* that lead to unstable grasps (negative reward), and
* that have been evaluated sufficiently,

by the slide's rule, for the update of ``Q(s, a)`` after reward ``r``, with ``0 <= beta <= 1``:

    Q(s, a) <- Q(s, a) + alpha [r + gamma Q(s', a') - Q(s, a)]   if 0 <= Q(s, a) < r * beta
               remove Q(s, a) from Q                              otherwise

(the slides: "we had good results with beta = 0.95"). ``Q(s, a)`` is the value *before* the
update. A grasp's first trial finds ``Q = 0``: it is kept iff ``r > 0`` (a stable grasp); as ``Q``
climbs towards ``r`` it is removed once ``Q >= beta r`` -- with ``alpha = 0.5`` after 5 updates,
since ``Q_n = r (1 - (1 - alpha)^n)`` and ``1 - 0.5^5 = 0.96875 >= 0.95 > 1 - 0.5^4``.

The rule is applied to the grasp action's updates, where ``r`` is the grasp's reward; a move's
reward is 0, so there ``0 <= Q < 0`` never holds and the rule would remove every move on its first
update -- the moves keep the plain TD update.
"""

from __future__ import annotations


def keeps(q: float, r: float, beta: float) -> bool:
    """The slide's condition ``0 <= Q(s, a) < r * beta``: update (True) or remove (False)."""
    return 0.0 <= q < r * beta


def check_beta(beta: float) -> None:
    if not 0.0 <= beta <= 1.0:
        raise ValueError(f"beta = {beta!r}: the slide's rule needs 0 <= beta <= 1")
