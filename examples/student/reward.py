"""Task 1, the reward function: a worked example.

    python train.py reward.fn._target_=examples.student.reward.closer_to_the_orb
    python train.py reward.fn._target_=examples.student.reward.closer_to_the_orb +reward.fn.weight=0.2

A reward function gets one ``orbcatch.plugins.Transition`` (state, action, next_state, the
env's reward, the unshaped game ``score``, terminated, truncated, info) and returns a float.
The game score is still what is logged and compared (``charts/episodic_game_score``); the
reward you return shows as ``charts/episodic_return``.
"""

from __future__ import annotations

import numpy as np

from orbcatch.plugins import Transition

BASKET_X, FIRST_ORB, ORB_FEATURES = 0, 4, 6  # the state layout of OrbCatchEnv's docstring


def target_orb_x(state: np.ndarray) -> float | None:
    """x in [-1, 1] of the lowest active good orb (slots are sorted lowest first), or None."""
    for k in range(FIRST_ORB, len(state), ORB_FEATURES):
        x, good, active = state[k], state[k + 4], state[k + 5]
        if active > 0 and good > 0:
            return float(x)
    return None


def closer_to_the_orb(t: Transition, weight: float = 0.1) -> float:
    """r = score + weight (1 - |x_basket - x_orb| / 2) after the step: a bonus in [0, weight]
    for being under the orb to catch, on top of the game score (not potential-based: it can
    change the optimal policy, compare with reward=potential)."""
    x_orb = target_orb_x(t.next_state)
    bonus = 0.0 if x_orb is None else weight * (1.0 - abs(float(t.next_state[BASKET_X]) - x_orb) / 2.0)
    return t.score + bonus
