"""Reward shaping for OrbCatch, added on top of the unshaped game score.

The game score (catch good +1, miss good -1, catch bad -1) is always the primary metric;
sweeps compare it, never the shaped return.  Each shaping term below is a number per
step, multiplied by its weight from config and added to the reward.  The *target* is the
lowest orb in the air that has the good colour (none: the terms are 0).

* ``distance`` -- reward distance reduction (lecture 000, "Reward Distance Reduction"):
  ``+1`` if the basket got closer to the target, ``|x' - x_g| < |x - x_g|``, else 0.
* ``backstep`` -- backstep punishment (lecture 000, "Backstep Punishment"): ``-1`` when the
  agent reverses its last move (LEFT after RIGHT or RIGHT after LEFT), else 0.
* ``potential`` -- potential-based shaping (Ng, Harada & Russell 1999):
  ``F = gamma * Phi(s') - Phi(s)`` with ``Phi(s) = -|x - x_g| / arena_width`` and
  ``Phi(terminal) = 0``; it leaves the optimal policy unchanged.
* ``step_cost`` -- ``-1`` every step.
"""

from __future__ import annotations

from collections.abc import Mapping

from orbcatch.errors import ConfigError

SHAPING_TERMS = ("distance", "backstep", "potential", "step_cost")


def check_weights(weights: Mapping[str, float] | None) -> dict[str, float]:
    """Validate shaping weights; unknown names raise ``ValueError`` listing the allowed ones."""
    weights = dict(weights or {})
    unknown = sorted(set(weights) - set(SHAPING_TERMS))
    if unknown:
        raise ConfigError(f"unknown reward shaping term(s) {unknown}; allowed: {list(SHAPING_TERMS)}")
    out = {}
    for name, w in weights.items():
        if isinstance(w, bool) or not isinstance(w, (int, float)):
            raise ConfigError(f"reward shaping weight {name} = {w!r}; allowed: a number")
        if w:
            out[name] = float(w)
    return out


class RewardShaper:
    """Computes the weighted shaping terms of one step from basket and target positions."""

    def __init__(self, weights: Mapping[str, float] | None, gamma: float, arena_width: float) -> None:
        if not 0.0 <= gamma <= 1.0:
            raise ConfigError(f"shaping gamma = {gamma!r} is out of range; allowed: [0, 1]")
        self.weights, self.gamma, self.arena_width = check_weights(weights), gamma, arena_width
        self.last_direction = 0

    def reset(self) -> None:
        self.last_direction = 0

    def potential(self, basket_x: float, target_x: float | None) -> float:
        """Phi(s) = -|x - x_g| / arena_width (0 when there is no target)."""
        return 0.0 if target_x is None else -abs(basket_x - target_x) / self.arena_width

    def __call__(self, direction: int, x: float, x_next: float, target: float | None,
                 target_next: float | None, terminated: bool) -> float:
        """Weighted sum of the shaping terms for the transition x -> x_next."""
        if not self.weights:
            return 0.0
        w, total = self.weights, 0.0
        if "distance" in w and target is not None and abs(x_next - target) < abs(x - target) - 1e-9:
            total += w["distance"]
        if "backstep" in w and direction and direction == -self.last_direction:
            total -= w["backstep"]
        if "potential" in w:
            phi_next = 0.0 if terminated else self.potential(x_next, target_next)
            total += w["potential"] * (self.gamma * phi_next - self.potential(x, target))
        if "step_cost" in w:
            total -= w["step_cost"]
        if direction:
            self.last_direction = direction
        return total
