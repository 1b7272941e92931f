"""One grasp, simulated: the fingers close on the object under pymunk physics.

The table is seen from above, so there is no gravity in the plane; the table's friction on the object
is the usual top-down pymunk construction: a ``PivotJoint`` and a ``GearJoint`` to the static body
with ``max_bias = 0`` and ``max_force = mu_table m g`` (the friction force can hold the object, never
push it). Each finger is a dynamic disc on a ``GrooveJoint`` rail of the (kinematic) palm, driven to
the rail's end by a ``PivotJoint`` whose ``max_force`` is the grip force and ``max_bias`` the closing
speed: a finger stops where it meets the object, and pushes it with at most the grip force. The
finger-object friction (``mu``) is pymunk's Coulomb friction, so a slanted contact slips, a badly
placed finger pushes or turns the object, and a grasp off the centre of gravity twists it.

A finger that would be lowered onto the object (it overlaps the object where it opens) cannot be
placed: the grasp has no contacts. After closing, the contacts (pymunk's arbiters) give the grasp's
contact points and inward normals for the wrench-space quality (``quality.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pymunk

from orbcatch.grasping.hand import Hand, rotate, to_world
from orbcatch.grasping.quality import ferrari_canny_epsilon
from orbcatch.grasping.shapes import ObjectSpec

G = 981.0  # cm / s^2
DT = 1.0 / 240.0


@dataclass(frozen=True)
class Physics:
    """Material and simulation constants (centimetres, kilograms, seconds)."""

    mu: float = 0.5            # finger-object friction coefficient (the friction cones' mu)
    mu_table: float = 0.4      # object-table friction
    density: float = 0.01      # kg / cm^2 of the object's top view
    settle_steps: int = 40     # steps after the fingers' travel time
    contact_slop: float = 0.05  # cm: a contact is a touch closer than this


@dataclass
class GraspResult:
    """What one closing of the hand did."""

    placed: bool                     # every finger could be lowered beside the object
    n_contacts: int                  # finger-object contact points after closing
    quality: float                   # Ferrari-Canny epsilon of those contacts (0 if < 2 contacts)
    shift: float                     # cm the object's centre of gravity moved while closing
    rotation: float                  # rad the object turned while closing
    net_force: float                 # |sum of contact forces on the fingers| (N): the F/T sensor's force
    lift_torque: float               # m g d: the wrist torque lifting off the centre of gravity (N cm)
    offset: float = 0.0              # d: cm from the palm centre to the object's centre of gravity
    points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))   # (k, 2) world contact points
    normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # (k, 2) inward unit normals
    frames: list = field(default_factory=list)  # snapshots (object pose, finger positions) for rendering


def object_body(spec: ObjectSpec, pose: tuple[float, float, float], physics: Physics,
                space: pymunk.Space) -> tuple[pymunk.Body, list[pymunk.Shape]]:
    """The object as one rigid body of convex parts, with the table's friction on it."""
    body = pymunk.Body()
    body.position, body.angle = pose[:2], pose[2]
    shapes: list[pymunk.Shape] = []
    for part in spec.parts:
        shape = (pymunk.Poly(body, part[1]) if part[0] == "poly" else pymunk.Circle(body, part[2], part[1]))
        shape.density, shape.friction = physics.density, physics.mu
        shapes.append(shape)
    space.add(body, *shapes)
    f = physics.mu_table * body.mass * G
    gyration = np.sqrt(body.moment / body.mass)
    pivot = pymunk.PivotJoint(space.static_body, body, (0, 0), body.center_of_gravity)
    gear = pymunk.GearJoint(space.static_body, body, 0.0, 1.0)
    pivot.max_bias = gear.max_bias = 0.0
    pivot.max_force, gear.max_force = f, f * gyration
    space.add(pivot, gear)
    return body, shapes


def centre_of_gravity(body: pymunk.Body) -> np.ndarray:
    return np.array(body.local_to_world(body.center_of_gravity))


def simulate_grasp(spec: ObjectSpec, object_pose: tuple[float, float, float], hand: Hand,
                   hand_pose: tuple[float, float, float], spread: float = 0.0,
                   physics: Physics = Physics(), record_every: int = 0) -> GraspResult:
    """Lower the open hand at ``hand_pose`` and close it; the contacts and what the object did."""
    space = pymunk.Space()
    space.iterations = 20
    body, obj_shapes = object_body(spec, object_pose, physics, space)
    start_cog, start_angle = centre_of_gravity(body), body.angle
    palm = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    palm.position, palm.angle = hand_pose[:2], hand_pose[2]
    space.add(palm)
    fingers, finger_shapes = [], []
    no_self = pymunk.ShapeFilter(group=1)
    for (open_pos, direction), force in zip(hand.rails(spread), hand.finger_forces(spread)):
        end = open_pos + direction * hand.opening * 1.1
        finger = pymunk.Body(0.05, pymunk.moment_for_circle(0.05, 0, hand.finger_radius))
        finger.position = tuple(to_world(hand_pose, open_pos))
        shape = pymunk.Circle(finger, hand.finger_radius)
        shape.friction, shape.filter = 1.0, no_self  # arbiter friction = product: mu
        rail = pymunk.GrooveJoint(palm, finger, tuple(open_pos), tuple(end), (0, 0))
        drive = pymunk.PivotJoint(palm, finger, tuple(end), (0, 0))
        drive.max_force, drive.max_bias = force, hand.close_speed
        space.add(finger, shape, rail, drive)
        fingers.append(finger)
        finger_shapes.append(shape)
    if any(os.point_query(f.position).distance < hand.finger_radius for f in fingers for os in obj_shapes):
        d = float(np.hypot(*(start_cog - np.asarray(hand_pose[:2]))))
        return GraspResult(False, 0, 0.0, 0.0, 0.0, 0.0, body.mass * G * d, d,
                           frames=[_snapshot(body, fingers)] if record_every else [])
    steps = int(np.ceil(hand.opening * 1.1 / hand.close_speed / DT)) + physics.settle_steps
    frames = []
    for step in range(steps):
        if record_every and step % record_every == 0:
            frames.append(_snapshot(body, fingers))
        space.step(DT)
    frames.append(_snapshot(body, fingers))
    points, normals, net = [], [], np.zeros(2)
    for finger, shape in zip(fingers, finger_shapes):
        def collect(arbiter: pymunk.Arbiter, shape=shape) -> None:
            sign = 1.0 if arbiter.shapes[0] is shape else -1.0  # pymunk's normal points from shapes[0] to [1]
            n = sign * np.array(arbiter.contact_point_set.normal)
            for p in arbiter.contact_point_set.points:
                if p.distance < physics.contact_slop:
                    points.append(np.array(p.point_a if sign > 0 else p.point_b))
                    normals.append(n)
            net[:] += sign * np.array(arbiter.total_impulse) / DT
        finger.each_arbiter(collect)
    cog = centre_of_gravity(body)
    pts, nrm = np.array(points).reshape(-1, 2), np.array(normals).reshape(-1, 2)
    local = np.array([rotate(-body.angle, p - cog) for p in pts]).reshape(-1, 2)
    local_n = np.array([rotate(-body.angle, n) for n in nrm]).reshape(-1, 2)
    quality = ferrari_canny_epsilon(local, local_n, physics.mu, spec.radius) if len(pts) >= 2 else 0.0
    d = float(np.hypot(*(cog - np.array(palm.position))))
    return GraspResult(True, len(pts), quality, float(np.hypot(*(cog - start_cog))), float(body.angle - start_angle),
                       float(np.hypot(*net)), body.mass * G * d, d, pts, nrm, frames)


def _snapshot(body: pymunk.Body, fingers: list[pymunk.Body]) -> tuple:
    return ((float(body.position.x), float(body.position.y), float(body.angle)),
            [(float(f.position.x), float(f.position.y)) for f in fingers])
