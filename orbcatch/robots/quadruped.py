"""A planar four-legged walker in pymunk, as a Gymnasium env (the "Aibo" of lecture 001).

A box body (0.6 m x 0.08 m, 3 kg) with four legs (front-left, front-right, rear-left,
rear-right; the left and right legs of a pair share a hip in the plane and pass through each
other).  Each leg is a thigh and a shank (0.2 m each) on pivot joints; each joint has a servo:
a ``pymunk.SimpleMotor`` whose rate follows the angle error, ``rate = gain * (target - angle)``,
capped at ``max_rate`` and driven with at most ``max_torque``.  The feet are rubber circles on a
flat floor.

============  ==============================================================================
actions       Box(-1, 1, (8,)): servo targets (hip, knee) per leg, scaled to JOINT_LOW..HIGH
observation   Box((13,)): body height, body angle, vx, vz, angular velocity, the 8 joint angles
reward        forward velocity dx/dt of the body over the control step (m/s)
termination   the walker falls: |body angle| > 1 rad or the body's centre below 0.1 m
randomness    per episode: floor friction ~ U(friction_range); every 0.1 s a push on the body
              ~ N(0, push_std) N s in x and z (the trial-to-trial noise of a real robot).
              ``reset(options={"pushes": array (n, 2)})`` supplies the pushes (PEGASUS).
============  ==============================================================================

Deterministic under ``reset(seed=...)``; the registered id ``orbcatch/RobotQuadruped-v0`` cuts
episodes at 150 steps (3 s).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pymunk

from orbcatch.robots.gait import SHANK, THIGH, leg_fk

JOINT_LOW = np.array([-1.5, -2.8] * 4)
JOINT_HIGH = np.array([1.5, 0.2] * 4)
HIPS_X = (0.25, 0.25, -0.25, -0.25)
BODY_SIZE, BODY_MASS, FOOT_RADIUS = (0.6, 0.08), 3.0, 0.02


def targets_to_action(targets: np.ndarray) -> np.ndarray:
    """Joint angles (rad) -> the env's action in [-1, 1]."""
    return np.clip(2 * (np.asarray(targets) - JOINT_LOW) / (JOINT_HIGH - JOINT_LOW) - 1, -1, 1)


class Walker:
    """The pymunk bodies, joints and servos of one walker; ``step(targets, dt)`` runs the physics."""

    def __init__(self, joint_angles: np.ndarray, friction: float, gain: float = 25.0, max_rate: float = 12.0,
                 max_torque: float = 12.0) -> None:
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -9.81)
        self.space.iterations = 10
        self.gain, self.max_rate = gain, max_rate
        floor = pymunk.Segment(self.space.static_body, (-10.0, 0.0), (200.0, 0.0), 0.0)
        floor.friction = friction
        self.space.add(floor)
        feet_z = [leg_fk(joint_angles[2 * i], joint_angles[2 * i + 1])[1] for i in range(4)]
        body_z = -min(feet_z) + FOOT_RADIUS + 0.002
        w, h = BODY_SIZE
        self.body = pymunk.Body(BODY_MASS, pymunk.moment_for_box(BODY_MASS, (w, h)))
        self.body.position = (0.0, body_z)
        robot = pymunk.ShapeFilter(group=1)  # the robot's parts never collide with each other
        box = pymunk.Poly.create_box(self.body, (w, h))
        box.filter, box.friction = robot, 0.5
        self.space.add(self.body, box)
        self.segments: list[pymunk.Body] = []  # thigh, shank, thigh, shank, ...
        self.motors: list[pymunk.SimpleMotor] = []
        for i, hip_x in enumerate(HIPS_X):
            hip_angle, knee_angle = joint_angles[2 * i], joint_angles[2 * i + 1]
            parent, anchor, angle = self.body, pymunk.Vec2d(hip_x, body_z), 0.0
            for j, (length, mass, rel) in enumerate(((THIGH, 0.25, hip_angle), (SHANK, 0.15, knee_angle))):
                angle += rel
                seg = pymunk.Body(mass, pymunk.moment_for_segment(mass, (0, 0), (0, -length), 0.015))
                seg.position, seg.angle = anchor, angle
                shape = pymunk.Segment(seg, (0, 0), (0, -length), 0.015)
                shape.filter, shape.friction = robot, 0.5
                self.space.add(seg, shape)
                if j == 1:
                    foot = pymunk.Circle(seg, FOOT_RADIUS, (0, -length))
                    foot.filter, foot.friction = robot, 1.2
                    self.space.add(foot)
                motor = pymunk.SimpleMotor(parent, seg, 0.0)
                motor.max_force = max_torque
                self.space.add(pymunk.PivotJoint(parent, seg, anchor), motor)
                self.segments.append(seg)
                self.motors.append(motor)
                parent, anchor = seg, seg.local_to_world((0, -length))

    def joint_angles(self) -> np.ndarray:
        """(8,) relative angles: hip = thigh - body, knee = shank - thigh."""
        return np.array(self._relative_angles())

    def _relative_angles(self) -> list[float]:
        body, s = self.body.angle, [seg.angle for seg in self.segments]
        return [s[0] - body, s[1] - s[0], s[2] - body, s[3] - s[2], s[4] - body, s[5] - s[4], s[6] - body,
                s[7] - s[6]]

    def step(self, targets, dt: float) -> None:
        """One physics step with the servos driven towards ``targets``.  SimpleMotor keeps
        parent.omega - child.omega = rate, so the relative angle moves at -rate."""
        gain, cap = self.gain, self.max_rate
        for motor, target, angle in zip(self.motors, targets, self._relative_angles()):
            motor.rate = -min(cap, max(-cap, gain * (target - angle)))
        self.space.step(dt)

    def state(self) -> np.ndarray:
        b = self.body
        return np.array([b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity,
                         *self.joint_angles()])


class QuadrupedEnv(gym.Env):
    """The walker as a Gymnasium env (the table in the module docstring is its manual)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, push_std: float = 0.1, friction_range: tuple[float, float] = (0.7, 1.0),
                 control_dt: float = 0.02, substeps: int = 2, render_mode: str | None = None) -> None:
        self.push_std, self.friction_range = float(push_std), tuple(friction_range)
        self.control_dt, self.substeps, self.render_mode = float(control_dt), int(substeps), render_mode
        self.action_space = gym.spaces.Box(-1.0, 1.0, (8,), np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (13,), np.float32)
        self.walker: Walker | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        pose = np.asarray(options.get("joint_angles", [0.3, -0.6] * 4), dtype=np.float64)
        friction = float(self.np_random.uniform(*self.friction_range))
        self.walker = Walker(pose, friction)
        pushes = options.get("pushes")
        self.pushes = None if pushes is None else np.asarray(pushes, dtype=np.float64)
        self.t, self.n_push = 0.0, 0
        return self._obs(), {"x": 0.0, "friction": friction}

    def _obs(self) -> np.ndarray:
        return self.walker.state().astype(np.float32)

    def _push(self) -> None:
        """A random push every 0.1 s: from the supplied table (PEGASUS) or from np_random."""
        if self.pushes is not None:
            impulse = self.pushes[self.n_push % len(self.pushes)]
        else:
            impulse = self.np_random.normal(0.0, self.push_std, 2)
        self.walker.body.apply_impulse_at_local_point((float(impulse[0]), float(impulse[1])))
        self.n_push += 1

    def step(self, action):
        targets = (JOINT_LOW + (np.clip(action, -1, 1) + 1) * 0.5 * (JOINT_HIGH - JOINT_LOW)).tolist()
        x0 = self.walker.body.position.x
        dt = self.control_dt / self.substeps
        for _ in range(self.substeps):
            self.walker.step(targets, dt)
            self.t += dt
            if self.t >= 0.1 * (self.n_push + 1) - 1e-9:
                self._push()
        body = self.walker.body
        reward = (body.position.x - x0) / self.control_dt
        fallen = abs(body.angle) > 1.0 or body.position.y < 0.1
        return self._obs(), float(reward), bool(fallen), False, {"x": float(body.position.x), "fallen": fallen}

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array" or self.walker is None:
            return None
        from orbcatch.robots.drawing import draw_space

        return draw_space(self.walker.space, centre_x=self.walker.body.position.x)
