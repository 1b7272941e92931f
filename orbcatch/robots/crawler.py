"""Lecture 002's crawling robot: a two-joint arm that drags its body, in pymunk.

A box body (0.3 m x 0.1 m, 2 kg) skids on the floor (friction 0.2); at its front an arm of two
links (0.2 m each, shoulder and elbow servos) ends in a rubber tip (friction 1.5).  The tip that
grips the floor while the arm swings back drags the body forward; lifted, it swings forward
again.  The slide's table has 16 states x 4 actions ("1st UP, 1st, 2nd UP, 2nd"): each joint has
``n_angles`` discrete positions, and an action moves one joint one position up or down.

============  ==============================================================================
actions       Discrete(4): 0 shoulder up, 1 shoulder down, 2 elbow up, 3 elbow down
observation   Discrete(n_angles^2): i_shoulder * n_angles + i_elbow
reward        the body's forward displacement during the move, in cm
episode       no termination; the registered id cuts at 200 moves
============  ==============================================================================

Each move lets the servos settle for ``move_seconds``; an action that would leave the range keeps
the arm where it is.  Reset puts the arm in a random position (from the seed) at x = 0.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pymunk

SHOULDER = (-0.4, 0.9)   # rad from the horizontal, positive up
ELBOW = (-2.0, -0.2)     # rad relative to the upper arm, negative bends down
LINK, BODY = 0.2, (0.3, 0.1)


class CrawlerEnv(gym.Env):
    """The crawler (the table in the module docstring is its manual)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, n_angles: int = 4, move_seconds: float = 0.3, render_mode: str | None = None) -> None:
        self.n, self.move_seconds, self.render_mode = int(n_angles), float(move_seconds), render_mode
        self.shoulder_angles = np.linspace(*SHOULDER, self.n)
        self.elbow_angles = np.linspace(*ELBOW, self.n)
        self.observation_space = gym.spaces.Discrete(self.n * self.n)
        self.action_space = gym.spaces.Discrete(4)
        self.space: pymunk.Space | None = None
        self.frames: list | None = None

    def _build(self) -> None:
        self.space = space = pymunk.Space()
        space.gravity = (0.0, -9.81)
        space.iterations = 20
        floor = pymunk.Segment(space.static_body, (-5.0, 0.0), (50.0, 0.0), 0.0)
        floor.friction = 1.0
        w, h = BODY
        self.body = pymunk.Body(2.0, pymunk.moment_for_box(2.0, (w, h)))
        self.body.position = (0.0, h / 2 + 0.001)
        box = pymunk.Poly.create_box(self.body, (w, h))
        box.friction, box.filter = 0.2, pymunk.ShapeFilter(group=1)
        space.add(floor, self.body, box)
        self.links, self.motors = [], []
        parent, anchor, angle = self.body, self.body.local_to_world((w / 2, h / 2)), 0.0
        for j, rel in enumerate((self.shoulder_angles[self.i], self.elbow_angles[self.k])):
            angle += rel
            link = pymunk.Body(0.1, pymunk.moment_for_segment(0.1, (0, 0), (LINK, 0), 0.01))
            link.position, link.angle = anchor, angle
            seg = pymunk.Segment(link, (0, 0), (LINK, 0), 0.01)
            seg.filter, seg.friction = pymunk.ShapeFilter(group=1), 0.3
            space.add(link, seg, pymunk.PivotJoint(parent, link, anchor))
            if j == 1:
                tip = pymunk.Circle(link, 0.015, (LINK, 0))
                tip.friction, tip.filter = 1.5, pymunk.ShapeFilter(group=1)
                space.add(tip)
            motor = pymunk.SimpleMotor(parent, link, 0.0)
            motor.max_force = 20.0
            space.add(motor)
            self.links.append(link)
            self.motors.append(motor)
            parent, anchor = link, link.local_to_world((LINK, 0))
        for _ in range(60):  # let the arm and body settle on the floor
            self._servo(1 / 120)

    def _servo(self, dt: float) -> None:
        targets = (self.shoulder_angles[self.i], self.elbow_angles[self.k])
        angles = (self.links[0].angle - self.body.angle, self.links[1].angle - self.links[0].angle)
        for motor, target, angle in zip(self.motors, targets, angles):
            motor.rate = -float(np.clip(10.0 * (target - angle), -6.0, 6.0))
        self.space.step(dt)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.i, self.k = (int(v) for v in self.np_random.integers(0, self.n, 2))
        self._build()
        self.x0 = self.body.position.x
        return self.i * self.n + self.k, {"x": 0.0}

    def step(self, action):
        a = int(action)
        if a == 0:
            self.i = min(self.i + 1, self.n - 1)
        elif a == 1:
            self.i = max(self.i - 1, 0)
        elif a == 2:
            self.k = min(self.k + 1, self.n - 1)
        else:
            self.k = max(self.k - 1, 0)
        x_before = self.body.position.x
        for t in range(round(self.move_seconds * 120)):
            self._servo(1 / 120)
            if self.frames is not None and t % 12 == 0:
                self.frames.append(self.render())
        x = self.body.position.x
        return self.i * self.n + self.k, float(100.0 * (x - x_before)), False, False, {"x": float(x - self.x0)}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self.space is None:
            return None
        from orbcatch.robots.drawing import draw_space

        return draw_space(self.space, centre_x=self.body.position.x + 0.25, scale=300.0)


def hand_written_gait(n: int) -> list[int]:
    """The cycle a person would program: shoulder down (tip to the floor in front), elbow down
    (bend: the gripping tip pulls the body forward), shoulder up (lift), elbow up (reach out
    again); each n - 1 moves, so the cycle spans the whole range of both joints."""
    return [1] * (n - 1) + [3] * (n - 1) + [0] * (n - 1) + [2] * (n - 1)
