"""Kohl & Stone's parameterised trot gait (lecture 001, "RL for Quadruped Locomotion [Kohl04]").

"Policy: no notion of state -- open loop control!"  The gait is a function of time only: each foot
runs around a *half-elliptical locus* (a straight stance stroke on the ground, a half-ellipse
through the air), the legs of a pair half a period apart, and inverse kinematics turns foot
positions into the servo targets of hip and knee.  The slide's 12 parameters:

====  ==================  =====================================================  =============
slot  name                meaning (planar walker, metres / seconds)              range
====  ==================  =====================================================  =============
0     front_height        front locus: lift of the half-ellipse                  [0, 0.10]
1     front_x             front locus: forward position of its centre (hip = 0)  [-0.10, 0.10]
2     front_y             front locus: "y-pos", here the front pair's phase      [0, 1]
3     rear_height         rear locus: lift                                       [0, 0.10]
4     rear_x              rear locus: forward position                           [-0.10, 0.10]
5     rear_y              rear locus: "y-pos", here the rear pair's phase        [0, 1]
6     locus_length        length of the stance stroke                            [0, 0.20]
7     locus_skew          lean of the swing ellipse (fraction of half a length)  [-1, 1]
8     front_body_height   height of the front of the body (hip above the foot)   [0.20, 0.36]
9     rear_body_height    height of the rear of the body                         [0.20, 0.36]
10    period              time of one cycle through the locus                    [0.25, 1.0]
11    ground_fraction     fraction of the cycle a foot is on the ground          [0.3, 0.9]
====  ==================  =====================================================  =============

The Aibo's loci live in 3-D, with a lateral y-position; a planar walker has no lateral axis, so
the two y slots hold what the planar model needs instead: where in the cycle each pair starts
(a trot: front 0, rear 0.5).  Everything else is Kohl & Stone's list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from orbcatch.errors import ConfigError

NAMES = ("front_height", "front_x", "front_y", "rear_height", "rear_x", "rear_y", "locus_length",
         "locus_skew", "front_body_height", "rear_body_height", "period", "ground_fraction")
LOW = np.array([0.0, -0.10, 0.0, 0.0, -0.10, 0.0, 0.0, -1.0, 0.20, 0.20, 0.25, 0.3])
HIGH = np.array([0.10, 0.10, 1.0, 0.10, 0.10, 1.0, 0.20, 1.0, 0.36, 0.36, 1.0, 0.9])
# a hand-set starting gait that walks slowly (Kohl & Stone also started from a hand-tuned gait)
DEFAULT = np.array([0.04, 0.0, 0.0, 0.04, 0.0, 0.5, 0.06, 0.0, 0.30, 0.30, 0.5, 0.6])
THIGH, SHANK = 0.2, 0.2  # leg segment lengths (m), see quadruped.py


def check_gait(theta, key: str = "gait") -> np.ndarray:
    """The 12 parameters as an array, or one ``ConfigError`` line naming the first one out of range."""
    theta = np.asarray(theta, dtype=np.float64)
    if theta.shape != (len(NAMES),):
        raise ConfigError(f"{key} has {theta.size} values; allowed: exactly {len(NAMES)} ({', '.join(NAMES)})")
    for i, name in enumerate(NAMES):
        if not (np.isfinite(theta[i]) and LOW[i] <= theta[i] <= HIGH[i]):
            raise ConfigError(f"{key}.{name} = {float(theta[i])!r} is out of its physical range; "
                              f"allowed: [{LOW[i]:g}, {HIGH[i]:g}]")
    return theta


def foot_in_locus(phase: float, centre_x: float, lift: float, body_height: float, length: float,
                  skew: float, ground_fraction: float) -> tuple[float, float]:
    """Foot position (x forward, z up) relative to the hip at ``phase`` in [0, 1).

    Stance (phase < ground_fraction): the foot slides back along the ground line z = -body_height
    from centre + length/2 to centre - length/2, pushing the body forward.  Swing: a half-ellipse
    of height ``lift`` back to the front, leaning by ``skew`` * length/2 at its top.
    """
    half = 0.5 * length
    if phase < ground_fraction:
        s = phase / ground_fraction
        return centre_x + half - length * s, -body_height
    s = (phase - ground_fraction) / (1.0 - ground_fraction)
    bump = math.sin(math.pi * s)
    return centre_x - half * math.cos(math.pi * s) + skew * half * bump, -body_height + lift * bump


def leg_ik(x: float, z: float, l1: float = THIGH, l2: float = SHANK) -> tuple[float, float]:
    """Hip and knee angles (rad, counter-clockwise, 0 = straight down) that put the foot at (x, z).

    Forward kinematics: foot = l1 (sin a, -cos a) + l2 (sin(a + k), -cos(a + k)).  The knee bends
    with k <= 0 (the foot trails the knee, as on a dog's hind leg); out-of-reach targets are
    projected onto the reachable annulus.
    """
    d = min(max(math.hypot(x, z), abs(l1 - l2) + 1e-3), l1 + l2 - 1e-3)
    cos_k = (d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    knee = -math.acos(min(1.0, max(-1.0, cos_k)))
    phi = math.atan2(x, -z)  # direction of the foot from the hip, from straight down
    hip = phi - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    return hip, knee


def leg_fk(hip: float, knee: float, l1: float = THIGH, l2: float = SHANK) -> tuple[float, float]:
    """The foot position of :func:`leg_ik`'s angle convention."""
    return (l1 * np.sin(hip) + l2 * np.sin(hip + knee), -l1 * np.cos(hip) - l2 * np.cos(hip + knee))


@dataclass(frozen=True)
class Gait:
    """The open-loop policy pi(t; theta): servo targets for the 8 joints at time t.

    Legs, in the quadruped's order: front-left, front-right, rear-left, rear-right.  The two legs
    of a pair are half a period apart; each pair starts at its own phase (slots 2 and 5).
    """

    theta: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "theta", check_gait(self.theta))
        object.__setattr__(self, "_p", dict(zip(NAMES, self.theta.tolist())))

    def joint_targets(self, t: float) -> np.ndarray:
        """(8,) target angles: (hip, knee) for each of the four legs."""
        p = self._p
        cycle = t / p["period"]
        out = np.empty(8)
        legs = (("front", 0.0), ("front", 0.5), ("rear", 0.0), ("rear", 0.5))
        for i, (end, shift) in enumerate(legs):
            phase = (cycle + p[f"{end}_y"] + shift) % 1.0
            x, z = foot_in_locus(phase, p[f"{end}_x"], p[f"{end}_height"], p[f"{end}_body_height"],
                                 p["locus_length"], p["locus_skew"], p["ground_fraction"])
            out[2 * i], out[2 * i + 1] = leg_ik(x, z)
        return out
