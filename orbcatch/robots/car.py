"""High-speed obstacle avoidance [Michels05]: a car among trees, seen through "monocular" features.

The world is a plane of circular obstacles (trees, radius 0.3-1 m, ``density`` per 100 m^2,
none within 4 m of the start); the car is a kinematic bicycle (wheelbase 0.5 m, top speed 5 m/s,
steering within +-0.5 rad), 0.3 m in radius, driven every 0.1 s.  The world is geometry only --
circles and rays in numpy, no contact dynamics to simulate: touching a tree ends the run.

The camera looks ahead over 60 degrees, cut into 16 vertical stripes (one steering direction
each).  A stripe's true depth is the shortest distance along 3 rays through it (20 m at most).
The car does not see depth: it sees per stripe three monocular cues of the nearest object, each
with noise (the random numbers a PEGASUS scenario fixes):

    ground   the image row where the object meets the ground, 0.4 m / d   (+ N(0, 0.03))
    size     its apparent width, r / d                                     (+ N(0, 0.03))
    haze     texture contrast, exp(-d / 8)                                 (+ N(0, 0.1))

``CarEnv`` (Gymnasium): observation the (16, 3) cues as (48,) float32; action Box(2): steering
angle and throttle in [-1, 1] / [0, 1]; reward the distance driven (m); termination on a crash.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

N_STRIPES, FOV, MAX_RANGE, RAYS = 16, np.deg2rad(60.0), 20.0, 3
CAR_RADIUS, WHEELBASE, V_MAX, STEER_MAX, DT = 0.3, 0.5, 5.0, 0.5, 0.1
NOISE = np.array([0.03, 0.03, 0.1])
STRIPE_ANGLES = (np.arange(N_STRIPES) + 0.5) / N_STRIPES * FOV - FOV / 2  # centre of each stripe, left < 0
_RAY_OFFSETS = ((np.arange(N_STRIPES * RAYS) + 0.5) / (N_STRIPES * RAYS) * FOV - FOV / 2)


def draw_forest(rng: np.random.Generator, density: float = 1.0, size: float = 300.0) -> np.ndarray:
    """(n, 3) trees (x, y, r) over a size x size square centred on the start, none within 4 m of it."""
    n = int(density * size * size / 100.0)
    trees = np.column_stack([rng.uniform(-size / 2, size / 2, (n, 2)), rng.uniform(0.3, 1.0, n)])
    return trees[np.hypot(trees[:, 0], trees[:, 1]) > 4.0 + trees[:, 2]]


def stripe_depths(x: float, y: float, heading: float, trees: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """True depth (16,) of each stripe and the radius (16,) of the tree it sees (0: nothing)."""
    near = trees[np.hypot(trees[:, 0] - x, trees[:, 1] - y) < MAX_RANGE + trees[:, 2]]
    angles = heading - _RAY_OFFSETS  # stripe 0 is the left edge of the image
    dirs = np.stack([np.cos(angles), np.sin(angles)], 1)                          # (R, 2)
    if len(near) == 0:
        return np.full(N_STRIPES, MAX_RANGE), np.zeros(N_STRIPES)
    rel = near[:, :2] - (x, y)                                                     # (T, 2)
    along = dirs @ rel.T                                                           # (R, T)
    perp2 = (rel ** 2).sum(1)[None, :] - along ** 2
    half = np.sqrt(np.maximum(near[:, 2][None, :] ** 2 - perp2, 0.0))
    hit = (perp2 <= near[:, 2][None, :] ** 2) & (along - half > 0)
    dist = np.where(hit, along - half, MAX_RANGE)
    first = dist.argmin(1)
    ray_d = np.minimum(dist[np.arange(len(dirs)), first], MAX_RANGE)
    ray_r = np.where(ray_d < MAX_RANGE, near[first, 2], 0.0)
    ray_d, ray_r = ray_d.reshape(N_STRIPES, RAYS), ray_r.reshape(N_STRIPES, RAYS)
    k = ray_d.argmin(1)
    return ray_d[np.arange(N_STRIPES), k], ray_r[np.arange(N_STRIPES), k]


def monocular_cues(depth: np.ndarray, radius: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """(16, 3) noisy cues (ground row, apparent size, haze) from the depths; xi ~ N(0, 1) (16, 3)."""
    d = np.maximum(depth, 0.05)
    clean = np.column_stack([0.4 / d, np.where(radius > 0, radius, 0.6) / d, np.exp(-d / 8.0)])
    return clean + NOISE * xi


def collides(x: float, y: float, trees: np.ndarray) -> bool:
    return bool((np.hypot(trees[:, 0] - x, trees[:, 1] - y) < trees[:, 2] + CAR_RADIUS).any())


class CarEnv(gym.Env):
    """The car in the forest (the module docstring is its manual)."""

    metadata = {"render_modes": []}

    def __init__(self, density: float = 1.0, throttle_v_max: float = V_MAX) -> None:
        self.density, self.v_max = float(density), float(throttle_v_max)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (N_STRIPES * 3,), np.float32)
        self.action_space = gym.spaces.Box(np.array([-1.0, 0.0], np.float32), np.array([1.0, 1.0], np.float32))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """``options``: ``trees`` (n, 3) and ``xi`` (steps, 16, 3) fix the scenario (PEGASUS)."""
        super().reset(seed=seed)
        options = options or {}
        self.trees = options.get("trees")
        if self.trees is None:
            self.trees = draw_forest(self.np_random, self.density)
        self.xi = options.get("xi")
        self.x, self.y, self.heading, self.t = 0.0, 0.0, float(options.get("heading", 0.0)), 0
        return self._observe(), {}

    def _observe(self) -> np.ndarray:
        self.depth, radius = stripe_depths(self.x, self.y, self.heading, self.trees)
        xi = self.xi[self.t % len(self.xi)] if self.xi is not None else self.np_random.standard_normal((N_STRIPES, 3))
        self.cues = monocular_cues(self.depth, radius, xi)
        return self.cues.reshape(-1).astype(np.float32)

    def step(self, action):
        steer = float(np.clip(action[0], -1, 1)) * STEER_MAX
        v = float(np.clip(action[1], 0, 1)) * self.v_max
        self.heading += v / WHEELBASE * np.tan(steer) * DT
        self.x += v * np.cos(self.heading) * DT
        self.y += v * np.sin(self.heading) * DT
        self.t += 1
        crashed = collides(self.x, self.y, self.trees)
        return self._observe(), v * DT, crashed, False, {"x": self.x, "y": self.y}
