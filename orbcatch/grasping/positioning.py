"""Positioning the parallel gripper over an object (lecture 000, "Grasping with RL: Partition of DOFs").

The gripper is perpendicular to the table, so three DOFs remain: ``x, y`` parallel to the table and
the rotation ``theta`` about the axis perpendicular to it. The camera sees the object once per
episode (the object does not move while the gripper is positioned): its optical centre of gravity
and principal axis ``phi`` from the image moments (``vision.py``). The goal pose puts the gripper's
centre on the optical centre of gravity and its closing line across the principal axis,
``theta = phi + pi / 2`` (mod pi: the two jaws are alike).

Rotations turn the gripper about the *wrist*, ``wrist_offset`` cm from the gripper's centre, as an
arm's last joint does: a rotation also moves the gripper's centre, so the rotation learner can
disturb what the translation learner reached (the slides: "it can happen, that the translation-learner
is disturbed by the rotation-learner").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orbcatch.grasping.render import Camera, object_mask, render
from orbcatch.grasping.shapes import ObjectSpec
from orbcatch.grasping.vision import moments

MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1))  # translation actions (x+, x-, y+, y-)
TURNS = (1, -1)                            # rotation actions (counter-clockwise, clockwise)


def wrap_half_pi(angle: float) -> float:
    """An orientation error of a two-jaw gripper, in [-pi/2, pi/2)."""
    return float((angle + np.pi / 2) % np.pi - np.pi / 2)


@dataclass
class PositioningTask:
    spec: ObjectSpec
    step_cm: float = 1.0
    step_deg: float = 10.0
    window: float = 8.0          # the gripper starts within +-window cm of the object
    wrist_offset: float = 3.0
    camera: Camera = field(default_factory=lambda: Camera(84, 36.0))
    gripper: np.ndarray = field(default_factory=lambda: np.zeros(3))  # (x, y, theta)
    target: np.ndarray = field(default_factory=lambda: np.zeros(2))   # the optical centre of gravity
    phi: float = 0.0
    object_pose: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def reset(self, rng: np.random.Generator) -> None:
        """A new object pose, seen by the camera; the gripper at a random pose nearby."""
        pose = (float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(0, np.pi)))
        self.object_pose = pose
        self.target, self.phi, _ = moments(object_mask(render(self.camera, self.spec, pose)), self.camera)
        offset = rng.uniform(-self.window, self.window, size=2)
        self.gripper = np.array([*(self.target + offset), rng.uniform(0, np.pi)])

    def translate(self, a: int) -> None:
        dx, dy = MOVES[a]
        self.gripper[:2] += self.step_cm * np.array([dx, dy], float)

    def rotate(self, a: int) -> None:
        """Turn by +-step_deg about the wrist (which lies ``wrist_offset`` cm along the gripper's normal)."""
        x, y, th = self.gripper
        wrist = np.array([x, y]) + self.wrist_offset * np.array([-np.sin(th), np.cos(th)])
        d = np.radians(self.step_deg) * TURNS[a]
        c, s = np.cos(d), np.sin(d)
        rel = np.array([x, y]) - wrist
        centre = wrist + np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
        self.gripper = np.array([centre[0], centre[1], th + d])

    def errors(self) -> tuple[float, float, float]:
        """(dx, dy) cm from the gripper's centre to the target, and the orientation error (rad)."""
        dx, dy = self.target - self.gripper[:2]
        return float(dx), float(dy), wrap_half_pi(self.gripper[2] - (self.phi + np.pi / 2))

    # --- the learners' state encodings ----------------------------------------------------
    def translation_state(self, size: float | None = None, k: int = 8) -> tuple[int, int]:
        """(dx, dy) in bins of ``size`` cm (default one step), clipped to +-k; (0, 0) is its goal."""
        size = size or self.step_cm
        dx, dy, _ = self.errors()
        return (int(np.clip(np.round(dx / size), -k, k)), int(np.clip(np.round(dy / size), -k, k)))

    def rotation_state(self) -> tuple[int]:
        """The orientation error in bins of one rotation step; (0,) is its goal."""
        return (int(np.round(np.degrees(self.errors()[2]) / self.step_deg)),)

    def frame(self, hand) -> np.ndarray:
        """The camera's picture of the object and the (open) gripper at its pose."""
        return render(self.camera, self.spec, self.object_pose, hand, tuple(self.gripper))
