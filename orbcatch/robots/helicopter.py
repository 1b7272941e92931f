"""A planar rotorcraft in pymunk: the "true" world of lecture 001's helicopter slides [Ng04].

One rigid body (5 kg, I = 0.2 kg m^2) in the vertical x-z plane.  The main rotor's thrust acts
along the body's up axis (-sin theta, cos theta); the cyclic tilts it with a torque; the air
drags (0.5 N s/m) and damps the rotation (0.4 N m s).  Wind is a gusty force: an AR(1) process
g_t = 0.9 g_{t-1} + sqrt(1 - 0.9^2) * wind_std * xi_t per axis, xi_t ~ N(0, 1).  Actions every
20 ms, as on the slide.

============  ==============================================================================
actions       Box(-1, 1, (2,)): collective a_0 (thrust m g (1 + 0.5 a_0)), cyclic a_1
              (torque 2 a_1 N m)
observation   Box((6,)): x, z, theta, vx, vz, omega (m, rad, m/s, rad/s)
reward        the hover reward of :func:`hover_reward` around the target (0, 2)
termination   |theta - theta*| > 1.2 rad or z < 0 (a crash); theta* = 0, or pi with ``inverted``
              (the collective pitch is then reversed: thrust along the body's down axis)
randomness    start state around the target, the wind's xi; ``reset(options={"start": s (6,),
              "xi": array (H, 2)})`` fixes both (a PEGASUS scenario)
============  ==============================================================================
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pymunk

MASS, INERTIA, G = 5.0, 0.2, 9.81
DRAG, ROT_DAMPING, THRUST_RANGE, TORQUE = 0.5, 0.4, 0.5, 2.0
DT, GUST = 0.02, 0.9
TARGET = np.array([0.0, 2.0])
START_SPREAD = np.array([0.5, 0.5, 0.1, 0.3, 0.3, 0.2])  # uniform +- around the hover state


def hover_reward(state: np.ndarray, action: np.ndarray, inverted: bool = False) -> np.ndarray:
    """The slide's quadratic reward: -(position error^2 + 0.1 angle error^2 + 0.01 |v|^2 + 0.001 |a|^2).
    ``inverted``: the desired angle is pi (upside down)."""
    s, a = np.atleast_2d(state), np.atleast_2d(action)
    angle = s[:, 2] - (np.pi if inverted else 0.0)
    return -((s[:, 0] - TARGET[0]) ** 2 + (s[:, 1] - TARGET[1]) ** 2 + 0.1 * angle ** 2
             + 0.01 * (s[:, 3] ** 2 + s[:, 4] ** 2) + 0.001 * (a ** 2).sum(1))


def draw_start(rng: np.random.Generator, m: int = 1, inverted: bool = False) -> np.ndarray:
    """(m, 6) start states uniformly around the hover state (0, 2, 0 or pi, 0, 0, 0)."""
    centre = np.array([TARGET[0], TARGET[1], np.pi if inverted else 0.0, 0, 0, 0])
    return centre + rng.uniform(-1, 1, (m, 6)) * START_SPREAD


class HelicopterEnv(gym.Env):
    """The pymunk rotorcraft (the table in the module docstring is its manual)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, wind_std: float = 3.0, inverted: bool = False, render_mode: str | None = None) -> None:
        self.wind_std, self.inverted, self.render_mode = float(wind_std), bool(inverted), render_mode
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (6,), np.float32)
        self.space: pymunk.Space | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        start = options.get("start")
        start = draw_start(self.np_random, 1, self.inverted)[0] if start is None else np.asarray(start, float)
        self.xi = None if options.get("xi") is None else np.asarray(options["xi"], float)
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -G)
        self.body = pymunk.Body(MASS, INERTIA)
        self.body.position, self.body.angle = (start[0], start[1]), start[2]
        self.body.velocity, self.body.angular_velocity = (start[3], start[4]), start[5]
        self.space.add(self.body, pymunk.Circle(self.body, 0.15))
        self.gust, self.t = np.zeros(2), 0
        return self.state().astype(np.float32), {}

    def state(self) -> np.ndarray:
        b = self.body
        return np.array([b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity])

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64), -1, 1)
        xi = self.xi[self.t % len(self.xi)] if self.xi is not None else self.np_random.standard_normal(2)
        self.gust = GUST * self.gust + np.sqrt(1 - GUST ** 2) * self.wind_std * xi
        b = self.body
        thrust = MASS * G * (1 + THRUST_RANGE * a[0]) * (-1.0 if self.inverted else 1.0)  # pitch reversed
        b.apply_force_at_local_point((0.0, thrust), (0.0, 0.0))      # along the body's up axis
        v = b.velocity
        b.apply_force_at_world_point((self.gust[0] - DRAG * v.x, self.gust[1] - DRAG * v.y), b.position)
        b.torque += TORQUE * a[1] - ROT_DAMPING * b.angular_velocity
        self.space.step(DT)
        self.t += 1
        s = self.state()
        crashed = abs(s[2] - (np.pi if self.inverted else 0.0)) > 1.2 or s[1] < 0.0
        reward = float(hover_reward(s, a, self.inverted)[0])
        return s.astype(np.float32), reward, bool(crashed), False, {"gust": self.gust.copy()}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self.space is None:
            return None
        from orbcatch.robots.drawing import draw_space

        def target(draw, to_px):
            x, y = to_px(TARGET)
            draw.ellipse([x - 4, y - 4, x + 4, y + 4], outline=(200, 0, 0))
            p, q = self.body.local_to_world((-0.4, 0.12)), self.body.local_to_world((0.4, 0.12))
            draw.line([to_px(p), to_px(q)], fill=(40, 90, 200), width=3)  # the rotor disc

        return draw_space(self.space, centre_x=0.0, scale=60.0, floor_px=10, extra=target)
