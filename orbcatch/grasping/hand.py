"""The two hands, reduced to the plane: a parallel two-finger gripper and a three-finger hand.

Both are a palm (the hand's pose ``(x, y, theta)`` over the table) with fingers on straight rails
through the palm centre. Finger ``k`` sits on the rail at angle ``phi_k`` (hand frame), ``opening``
centimetres out, and closes towards the centre.

* ``parallel``: ``phi = (0, pi)``, two opposing fingers (the slides' "Parallel Gripper").
* ``barrett``: the slides' BarrettHand BH-262 seen from above: a thumb at ``phi = 0`` and two fingers
  at ``pi -+ spread / 2``. ``spread = 0`` puts the two fingers side by side opposite the thumb (a
  pinch); ``spread = 2 pi / 3`` spaces all three at 120 degrees (the "variable spread angle").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

HANDS = ("parallel", "barrett")
SPREAD_MAX = 2 * np.pi / 3


@dataclass(frozen=True)
class Hand:
    """A hand type and its size (centimetres, newtons)."""

    kind: str = "barrett"
    opening: float = 9.0          # distance of each open fingertip from the palm centre
    finger_radius: float = 0.8    # the fingertip is a disc
    finger_gap: float = 2.2       # barrett at spread 0: the two fingers' centres this far apart
    grip_force: float = 400.0     # max force of each finger's drive
    close_speed: float = 25.0     # cm/s

    def __post_init__(self) -> None:
        if self.kind not in HANDS:
            raise ValueError(f"hand = {self.kind!r}: allowed hands are {', '.join(HANDS)}")

    @property
    def n_fingers(self) -> int:
        return 2 if self.kind == "parallel" else 3

    @property
    def width(self) -> float:
        """The open hand's span: what must fit on the table."""
        return 2 * (self.opening + self.finger_radius)

    def rails(self, spread: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per finger ``(open position, closing direction)`` in the hand frame (unit direction)."""
        if self.kind == "parallel":
            phis, offsets = (0.0, np.pi), (0.0, 0.0)
        else:
            s = float(np.clip(spread, 0.0, SPREAD_MAX))
            phis = (0.0, np.pi - s / 2, np.pi + s / 2)
            # at small spread the two fingers' rails are parallel lines finger_gap apart, not one line
            side = self.finger_gap / 2 * max(0.0, 1 - s / (np.pi / 6))
            offsets = (0.0, -side, side)
        rails = []
        for phi, off in zip(phis, offsets):
            out = np.array([np.cos(phi), np.sin(phi)])
            normal = np.array([-out[1], out[0]])
            rails.append((self.opening * out + off * normal, -out))
        return rails

    def finger_forces(self, spread: float) -> list[float]:
        """Each finger's grip force: the thumb's balances the two fingers' pull, ``2 F cos(spread / 2)``,
        so a centred grasp is in equilibrium and the object moves only when the contacts are bad."""
        if self.kind == "parallel":
            return [self.grip_force] * 2
        s = float(np.clip(spread, 0.0, SPREAD_MAX))
        return [2 * self.grip_force * np.cos(s / 2), self.grip_force, self.grip_force]


def to_world(pose: tuple[float, float, float], local: np.ndarray) -> np.ndarray:
    """A hand-frame (or object-frame) point in the world, for the frame's pose ``(x, y, theta)``."""
    x, y, th = pose
    c, s = np.cos(th), np.sin(th)
    return np.array([x + c * local[0] - s * local[1], y + s * local[0] + c * local[1]])


def rotate(theta: float, v: np.ndarray) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])
