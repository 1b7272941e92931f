"""The goal levels of OrbCatch.

Each level is a :class:`LevelSpec`: plain numbers, so that a YAML file under
``conf/env/`` (or a keyword argument of ``gymnasium.make``) can change any of them and a
user can build a level 6 without touching code.  The ladder, easiest first:

1. one orb at a time, slow, no bounce;
2. several orbs at once, faster, bouncing off the walls;
3. good and bad orbs (two colours): catch the good, avoid the bad;
4. a *high-level goal*: which colour is good flips during the episode, shown by a cue
   band at the top of the frame, so the agent must read the goal from the pixels;
5. pegs that deflect the orbs, and a wider arena (``arena_scale`` > 1).

World units: the arena is ``400 * arena_scale`` wide and ``400`` high, y points up,
time in seconds.  One agent step advances the world ``physics_substeps * substep_dt``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from orbcatch.errors import ConfigError

ARENA_BASE_WIDTH = 400.0
ARENA_HEIGHT = 400.0
WALL_THICKNESS = 4.0  # walls, floor and the basket's rim are segments of radius WALL_THICKNESS / 2
CUE_MODES = (False, True, "wrong", "frozen", "orbs")  # values of LevelSpec.show_goal_cue


@dataclass(frozen=True)
class LevelSpec:
    """Every parameter of one goal level (all of them can be set from config)."""

    name: str = "custom"
    arena_scale: float = 1.0  # arena width = 400 * arena_scale
    max_orbs: int = 1  # orbs in the air at once
    spawn_interval: int = 8  # agent steps between two spawns
    orb_radius: float = 12.0
    orb_speed: float = 60.0  # initial downward speed
    orb_vx_max: float = 0.0  # initial horizontal speed drawn from U(-vx_max, vx_max)
    gravity: float = 120.0
    elasticity: float = 0.0  # bounciness of walls, pegs and orbs, in [0, 1]
    bad_orb_prob: float = 0.0  # probability that a new orb has the "other" colour
    goal_switch_interval: int = 0  # agent steps between goal-colour flips (0 = never)
    show_goal_cue: bool | str = False  # draw the good colour as a band at the top of the frame;
    # for the goal-cue test also "wrong" (always the other colour) or "frozen" (colour 0 forever);
    # "orbs", a diagnostic of the pixel gap: each orb drawn in colour 0 while good, colour 1 while
    # bad, the band frozen at colour 0 (the frame shows goodness, nothing to bind band to orb)
    obstacles: tuple[tuple[float, float, float], ...] = ()  # pegs (x_frac, y_frac, radius)
    basket_width: float = 70.0
    basket_accel: float = 1800.0  # acceleration while LEFT/RIGHT is held
    basket_max_speed: float = 320.0
    basket_friction: float = 0.25  # fraction of the speed lost per step when NOOP
    lives: int = 3  # misses of good orbs before the episode terminates
    physics_substeps: int = 3
    substep_dt: float = 1.0 / 60.0

    @property
    def arena_width(self) -> float:
        return ARENA_BASE_WIDTH * self.arena_scale

    def max_orb_speed(self) -> float:
        """An upper bound on an orb's speed: |v| <= sqrt(v0^2 + vx_max^2 + 2 g H) + basket_max_speed.

        Energy conservation from the spawn point (below the ceiling, so a fall of at most H):
        bounces with elasticity <= 1 add no energy; the basket's rim is inelastic, so its push
        adds at most the basket's own speed.
        """
        return math.sqrt(self.orb_speed ** 2 + self.orb_vx_max ** 2 + 2 * self.gravity * ARENA_HEIGHT) \
            + self.basket_max_speed

    def tunnel_speed(self) -> float:
        """The speed at which an orb moves its radius plus a wall's half thickness in one sub-step.

        pymunk tests for collisions at the end of each sub-step (discrete collision detection):
        an orb whose centre moves further than ``orb_radius + WALL_THICKNESS / 2`` in one
        sub-step can land beyond a wall's centre line and be pushed out on the far side.
        """
        return (self.orb_radius + WALL_THICKNESS / 2) / self.substep_dt

    def validate(self) -> LevelSpec:
        """Raise ``ValueError`` naming the field and its allowed values if out of range."""
        checks: list[tuple[str, bool, str]] = [
            ("arena_scale", self.arena_scale > 0, "> 0"),
            ("max_orbs", self.max_orbs >= 1, "an integer >= 1"),
            ("spawn_interval", self.spawn_interval >= 1, "an integer >= 1"),
            ("orb_radius", 0 < self.orb_radius < ARENA_HEIGHT / 4, f"in (0, {ARENA_HEIGHT / 4:g})"),
            ("orb_speed", self.orb_speed >= 0, ">= 0"),
            ("orb_vx_max", self.orb_vx_max >= 0, ">= 0"),
            ("gravity", self.gravity > 0, "> 0"),
            ("elasticity", 0 <= self.elasticity <= 1, "in [0, 1]"),
            ("bad_orb_prob", 0 <= self.bad_orb_prob <= 1, "in [0, 1]"),
            ("goal_switch_interval", self.goal_switch_interval >= 0, "an integer >= 0 (0 = never)"),
            ("show_goal_cue", self.show_goal_cue in CUE_MODES, f"one of {list(CUE_MODES)}"),
            ("basket_width", 2 * self.orb_radius < self.basket_width < self.arena_width,
             f"between 2 * orb_radius ({2 * self.orb_radius:g}) and the arena width "
             f"({self.arena_width:g} = 400 * arena_scale)"),
            ("basket_accel", self.basket_accel > 0, "> 0"),
            ("basket_max_speed", self.basket_max_speed > 0, "> 0"),
            ("basket_friction", 0 <= self.basket_friction <= 1, "in [0, 1]"),
            ("lives", self.lives >= 1, "an integer >= 1"),
            ("physics_substeps", self.physics_substeps >= 1, "an integer >= 1"),
            ("substep_dt", 0 < self.substep_dt <= 0.1, "in (0, 0.1] seconds"),
        ]
        for f in fields(self):  # inf and nan pass every range check below: refused first
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise ConfigError(f"LevelSpec '{self.name}': {f.name} = {value!r} is not a finite number; "
                                  "allowed: a finite float (see conf/env/level1.yaml for the ranges)")
        for name, ok, allowed in checks:
            if not ok:
                raise ConfigError(
                    f"LevelSpec '{self.name}': {name} = {getattr(self, name)!r} is out of range; "
                    f"allowed: {allowed}"
                )
        if self.max_orb_speed() > self.tunnel_speed():
            raise ConfigError(
                f"LevelSpec '{self.name}': orbs can reach {self.max_orb_speed():.0f} units/s (from orb_speed, "
                f"orb_vx_max, gravity and basket_max_speed), faster than the {self.tunnel_speed():.0f} units/s "
                f"at which one physics sub-step carries an orb through a wall; allowed: substep_dt <= "
                f"{(self.orb_radius + WALL_THICKNESS / 2) / self.max_orb_speed():.4g} (raise physics_substeps "
                "to keep the step's length), a larger orb_radius, or slower orbs")
        for i, peg in enumerate(self.obstacles):
            if len(peg) != 3:
                raise ConfigError(f"LevelSpec '{self.name}': obstacles[{i}] = {peg!r}; "
                                 "allowed: a triple (x_frac, y_frac, radius)")
            x, y, r = peg
            if not (0 <= x <= 1 and 0 <= y <= 1 and r > 0):
                raise ConfigError(f"LevelSpec '{self.name}': obstacles[{i}] = {peg!r} is out of "
                                 "range; allowed: x_frac and y_frac in [0, 1], radius > 0")
        return self


LEVELS: dict[int, LevelSpec] = {
    1: LevelSpec(name="level1", basket_max_speed=200.0),  # slow: fine control at frame skip 4
    2: LevelSpec(name="level2", max_orbs=3, spawn_interval=12, orb_speed=110.0,
                 orb_vx_max=140.0, gravity=160.0, elasticity=0.8, lives=5),
    3: LevelSpec(name="level3", max_orbs=3, spawn_interval=12, orb_speed=110.0,
                 orb_vx_max=140.0, gravity=160.0, elasticity=0.8, bad_orb_prob=0.4,
                 show_goal_cue=True, lives=5),
    4: LevelSpec(name="level4", max_orbs=3, spawn_interval=12, orb_speed=110.0,
                 orb_vx_max=140.0, gravity=160.0, elasticity=0.8, bad_orb_prob=0.5,
                 goal_switch_interval=150, show_goal_cue=True, lives=5),
    5: LevelSpec(name="level5", arena_scale=1.5, max_orbs=4, spawn_interval=10,
                 orb_speed=110.0, orb_vx_max=140.0, gravity=160.0, elasticity=0.8,
                 bad_orb_prob=0.5, goal_switch_interval=150, show_goal_cue=True, lives=5,
                 obstacles=((0.2, 0.55, 14.0), (0.4, 0.4, 14.0), (0.6, 0.55, 14.0),
                            (0.8, 0.4, 14.0), (0.5, 0.7, 14.0))),
}

_FIELDS = {f.name: f for f in dataclasses.fields(LevelSpec)}


def make_level(level: int | str | LevelSpec | Mapping[str, Any] = 1, **overrides: Any) -> LevelSpec:
    """Resolve a level number, name, spec or mapping of fields (plus overrides) to a valid spec.

    A mapping may hold ``base`` (a level number to start from) and any LevelSpec field.
    """
    if isinstance(level, LevelSpec):
        base, fields = level, {}
    elif isinstance(level, Mapping):
        fields = dict(level)
        base = _named(fields.pop("base", 1))
    else:
        base, fields = _named(level), {}
    fields.update(overrides)
    unknown = sorted(set(fields) - set(_FIELDS))
    if unknown:
        raise ConfigError(f"unknown level field(s) {unknown}; allowed: {sorted(_FIELDS)}")
    if "obstacles" in fields:
        fields["obstacles"] = tuple(tuple(float(v) for v in peg) for peg in fields["obstacles"])
    return dataclasses.replace(base, **fields).validate()


def _named(level: int | str) -> LevelSpec:
    key = level
    if isinstance(level, str) and level.removeprefix("level").isdigit():
        key = int(level.removeprefix("level"))
    if isinstance(key, bool) or key not in LEVELS:
        raise ConfigError(f"unknown level {level!r}; allowed: {sorted(LEVELS)} "
                         "(or a LevelSpec / mapping of LevelSpec fields)")
    return LEVELS[key]
