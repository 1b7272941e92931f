"""The pymunk world of OrbCatch: walls, floor, a basket with inertia, orbs, pegs.

The env owns the rules (score, lives, goal); this module owns the physics.  Catches and
misses are detected by pymunk collision callbacks (``Space.on_collision``, pymunk >= 7):
an orb touching the sensor inside the basket's mouth is a catch, an orb touching the
floor is a miss.  Resolved orbs are removed after the physics sub-step that saw them.

Tunnelling: ``LevelSpec.validate`` refuses a level whose orbs could cross a wall in one
sub-step (``max_orb_speed() > tunnel_speed()``), and an orb found outside the arena all the
same (an energy-transferring pile-up the bound does not cover) counts as missed: every orb
that leaves the arena is counted (``World.escaped`` says how many left through a wall).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pymunk

from orbcatch.envs.levels import ARENA_HEIGHT, WALL_THICKNESS, LevelSpec

ORB, CATCH_ZONE, FLOOR = 1, 2, 3  # pymunk collision types
BASKET_HEIGHT = 26.0
BASKET_FLOOR_GAP = 2.0
CUE_BAND = 14.0  # world units at the top reserved for the goal cue


def _height(orb_state: tuple) -> float:
    return orb_state[1]


@dataclass(eq=False)  # hashed by identity: orbs are dict keys
class Orb:
    body: pymunk.Body
    shape: pymunk.Circle
    colour: int  # 0 or 1


@dataclass
class StepEvents:
    """What happened during one agent step, split by orb colour."""

    caught: list[int] = field(default_factory=list)  # colours of the caught orbs
    missed: list[int] = field(default_factory=list)  # colours of the orbs that hit the floor


NO_EVENTS = StepEvents()  # shared by the (many) steps where nothing happens: never mutated


class World:
    """A pymunk space holding one OrbCatch arena; ``step(direction)`` advances one agent step."""

    def __init__(self, spec: LevelSpec, rng: np.random.Generator) -> None:
        self.spec, self.rng = spec, rng
        self.width, self.height = spec.arena_width, ARENA_HEIGHT
        self.step_dt = spec.physics_substeps * spec.substep_dt
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -spec.gravity)
        self.orbs: list[Orb] = []
        self._by_shape: dict[pymunk.Shape, Orb] = {}
        self._resolved: dict[Orb, bool] = {}  # orb -> caught (True) or missed (False)
        self.escaped = 0  # orbs that left the arena other than through the floor (counted as missed)
        self._build_arena()
        self._build_basket()
        self.space.on_collision(ORB, CATCH_ZONE, begin=self._on_resolve, data=True)
        self.space.on_collision(ORB, FLOOR, begin=self._on_resolve, data=False)

    # --- construction -------------------------------------------------------------------
    def _build_arena(self) -> None:
        w, h, e, static = self.width, self.height, self.spec.elasticity, self.space.static_body
        walls = [((0, 0), (0, h)), ((w, 0), (w, h)), ((0, h), (w, h))]
        for a, b in walls:
            seg = pymunk.Segment(static, a, b, WALL_THICKNESS / 2)
            seg.elasticity, seg.friction = e, 0.3
            self.space.add(seg)
        floor = pymunk.Segment(static, (0, 0), (w, 0), WALL_THICKNESS / 2)
        floor.collision_type = FLOOR
        self.space.add(floor)
        for x_frac, y_frac, radius in self.spec.obstacles:
            peg = pymunk.Circle(static, radius, (x_frac * w, y_frac * h))
            peg.elasticity, peg.friction = e, 0.3
            self.space.add(peg)

    def _build_basket(self) -> None:
        half, top = self.spec.basket_width / 2, BASKET_HEIGHT
        self.basket = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.basket.position = (self.width / 2, BASKET_FLOOR_GAP)
        self.space.add(self.basket)
        rim = [((-half, 0), (half, 0)), ((-half, 0), (-half, top)), ((half, 0), (half, top))]
        for a, b in rim:
            seg = pymunk.Segment(self.basket, a, b, 2.0)
            seg.elasticity, seg.friction = 0.0, 0.8
            self.space.add(seg)
        zone = pymunk.Poly.create_box_bb(self.basket, pymunk.BB(-half + 2, 2, half - 2, top * 0.6))
        zone.sensor, zone.collision_type = True, CATCH_ZONE
        self.space.add(zone)
        self.basket_x, self.basket_vx, self._set_vx = self.width / 2, 0.0, 0.0
        half = self.spec.basket_width / 2 + WALL_THICKNESS / 2
        self._basket_range = (half, self.width - half)  # where the basket's centre can go
        self.orb_cache: list[tuple[float, float, int, pymunk.Body]] = []  # after the last step

    # --- dynamics -----------------------------------------------------------------------
    def spawn_orb(self, colour: int) -> None:
        s = self.spec
        x = self.rng.uniform(s.orb_radius + WALL_THICKNESS, self.width - s.orb_radius - WALL_THICKNESS)
        self._add_orb(colour, (float(x), self.height - CUE_BAND - s.orb_radius - WALL_THICKNESS),
                      (float(self.rng.uniform(-s.orb_vx_max, s.orb_vx_max)), -s.orb_speed))

    def _add_orb(self, colour: int, position: tuple[float, float], velocity: tuple[float, float],
                 angle: float = 0.0, angular_velocity: float = 0.0) -> None:
        s = self.spec
        body = pymunk.Body(1.0, pymunk.moment_for_circle(1.0, 0, s.orb_radius))
        body.position, body.velocity = position, velocity
        body.angle, body.angular_velocity = angle, angular_velocity
        shape = pymunk.Circle(body, s.orb_radius)
        shape.elasticity, shape.friction, shape.collision_type = s.elasticity, 0.3, ORB
        self.space.add(body, shape)
        orb = Orb(body, shape, colour)
        self.orbs.append(orb)
        self._by_shape[shape] = orb
        self.orb_cache = self.orb_states()

    def step(self, direction: int) -> StepEvents:
        """Advance one agent step; ``direction`` is -1 (LEFT), 0 (NOOP) or +1 (RIGHT).

        The basket has inertia: v <- clip(v + direction * accel * dt, +-max_speed) while a
        direction is held, v <- (1 - friction) * v otherwise; the walls stop it.
        """
        s, dt = self.spec, self.step_dt
        if direction:
            v = self.basket_vx + direction * s.basket_accel * dt
            v = min(max(v, -s.basket_max_speed), s.basket_max_speed)
        else:
            v = self.basket_vx * (1.0 - s.basket_friction)
        lo, hi = self._basket_range
        target = self.basket_x + v * dt
        hit_wall = not (lo <= target <= hi)
        if hit_wall:  # arrive exactly at the wall this step, then stop
            target = min(max(target, lo), hi)
            v = (target - self.basket_x) / dt
        if v != self._set_vx:
            self.basket.velocity = (v, 0.0)
            self._set_vx = v
        events, space, substep_dt = NO_EVENTS, self.space, s.substep_dt
        for _ in range(s.physics_substeps):
            space.step(substep_dt)
            if self._resolved:
                if events is NO_EVENTS:
                    events = StepEvents()
                self._remove_resolved(events)
        self.basket_x = target  # pymunk integrated the same x; we keep our copy to skip a read
        self.basket_vx = 0.0 if hit_wall else v
        self.orb_cache = self.orb_states()
        if self.orb_cache and self._outside(self.orb_cache):
            if events is NO_EVENTS:
                events = StepEvents()
            self._remove_resolved(events)
            self.orb_cache = self.orb_states()
        return events

    def _outside(self, orbs: list[tuple[float, float, int, pymunk.Body]]) -> bool:
        """Mark every orb whose centre is outside the arena as missed; True if there was one."""
        w, h = self.width, self.height
        if all(0.0 <= x <= w and 0.0 <= y <= h for x, y, _, _ in orbs):
            return False
        for orb in self.orbs:
            x, y = orb.body.position
            if not (0.0 <= x <= w and 0.0 <= y <= h):
                self._resolved[orb] = False
                self.escaped += 1
        return True

    def _on_resolve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, caught: bool) -> None:
        orb = self._by_shape.get(arbiter.shapes[0])
        if orb is not None and orb not in self._resolved:
            self._resolved[orb] = caught
        arbiter.process_collision = False

    def _remove_resolved(self, events: StepEvents) -> None:
        for orb, caught in self._resolved.items():
            (events.caught if caught else events.missed).append(orb.colour)
            self.space.remove(orb.body, orb.shape)
            del self._by_shape[orb.shape]
            self.orbs.remove(orb)
        self._resolved.clear()

    # --- state as plain data (a resumed run goes on inside its episode) -----------------
    def get_state(self) -> dict:
        """The basket and every orb (position, velocity, angle, spin, colour), in spawn order.

        pymunk's contact cache (the impulses it warm-starts touching bodies with) is not part
        of it: restored in free flight the world continues bit for bit; restored while an orb
        rests on something, it continues as a freshly made contact would."""
        b = self.basket
        return {"basket": [self.basket_x, self.basket_vx, self._set_vx, *b.position, *b.velocity],
                "escaped": self.escaped,
                "orbs": [[o.colour, *o.body.position, *o.body.velocity, o.body.angle, o.body.angular_velocity]
                         for o in self.orbs]}

    def set_state(self, state: dict) -> None:
        for orb in list(self.orbs):
            self.space.remove(orb.body, orb.shape)
        self.orbs.clear()
        self._by_shape.clear()
        self._resolved.clear()
        self.basket_x, self.basket_vx, self._set_vx, px, py, vx, vy = state["basket"]
        self.basket.position, self.basket.velocity = (px, py), (vx, vy)
        self.escaped = int(state["escaped"])
        for colour, x, y, vx, vy, angle, spin in state["orbs"]:
            self._add_orb(int(colour), (x, y), (vx, vy), angle, spin)
        self.space.reindex_shapes_for_body(self.basket)
        self.orb_cache = self.orb_states()

    def orb_states(self) -> list[tuple[float, float, int, pymunk.Body]]:
        """(x, y, colour, body) of every orb in the air, lowest first (velocity: ``body``)."""
        out = [(*orb.body.position, orb.colour, orb.body) for orb in self.orbs]
        if len(out) > 1:
            out.sort(key=_height)
        return out
