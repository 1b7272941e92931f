"""Physics that cannot tunnel: the speed limit of a level, and every orb that leaves is counted."""

import math

import gymnasium as gym
import numpy as np
import pytest

import orbcatch
from orbcatch.envs.levels import ARENA_HEIGHT, LevelSpec, make_level
from orbcatch.envs.physics import World
from orbcatch.errors import ConfigError

DIRECTIONS = [(-1.0, -0.03), (1.0, -0.03), (0.0, -1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 0.2), (1.0, 0.2)]


def test_speed_bound_and_limit_by_hand():
    lvl = make_level(2)  # v0 = 110, vx = 140, g = 160, basket 320, r = 12, sub-step 1/60 s
    assert lvl.max_orb_speed() == pytest.approx(math.sqrt(110 ** 2 + 140 ** 2 + 2 * 160 * 400) + 320)
    assert lvl.max_orb_speed() == pytest.approx(719.62, abs=0.01)
    assert lvl.tunnel_speed() == pytest.approx((12 + 2) * 60)


def test_a_level_that_asks_for_more_is_refused_with_one_line():
    with pytest.raises(ConfigError, match=r"orbs can reach 1032 units/s .* allowed: substep_dt <= 0\.01356") as err:
        gym.make(orbcatch.ENV_ID, level={"base": 2, "orb_speed": 600.0})
    assert "\n" not in str(err.value)
    fine = make_level(2, orb_speed=600.0, physics_substeps=6, substep_dt=1 / 120)  # the same step length
    assert fine.max_orb_speed() <= fine.tunnel_speed()


def _fastest_level(**kw) -> LevelSpec:
    """A level whose orbs may move at the limit: tiny gravity and basket speed, v0 just under it."""
    base = dict(name="fastest", gravity=1e-6, basket_max_speed=1e-3, elasticity=1.0, physics_substeps=1,
                max_orbs=len(DIRECTIONS), basket_width=30.0)
    base.update(kw)
    probe = LevelSpec(**base)
    v0 = probe.tunnel_speed() - probe.basket_max_speed - 1e-3
    return make_level(LevelSpec(**base, orb_speed=v0))


def _launch(world: World, speed: float) -> None:
    for i, (dx, dy) in enumerate(DIRECTIONS):
        world.spawn_orb(0)
        body = world.orbs[-1].body
        n = math.hypot(dx, dy)
        body.position = (world.width * (0.2 + 0.6 * i / len(DIRECTIONS)), ARENA_HEIGHT * 0.5 + 10 * i)
        body.velocity = (speed * dx / n, speed * dy / n)


def _fly(world: World, steps: int) -> tuple[int, int, float]:
    """Step with one sub-step per step; (orbs seen outside, orbs resolved, the fastest speed seen)."""
    outside, resolved, fastest = 0, 0, 0.0
    for _ in range(steps):
        for orb in world.orbs:
            x, y = orb.body.position
            outside += not (0 <= x <= world.width and 0 <= y <= world.height)
            fastest = max(fastest, orb.body.velocity.length)
        events = world.step(0)
        resolved += len(events.missed) + len(events.caught)
    return outside, resolved, fastest


@pytest.mark.parametrize("orb_radius", [4.0, 12.0])
def test_orbs_at_the_fastest_allowed_speed_never_leave_the_arena(orb_radius):
    level = _fastest_level(orb_radius=orb_radius)
    world = World(level, np.random.default_rng(0))
    _launch(world, level.orb_speed)
    outside, resolved, fastest = _fly(world, 900)
    assert fastest > 0.9 * level.tunnel_speed()  # they did fly at (about) the limit
    assert outside == 0 and world.escaped == 0
    assert resolved >= 1 and resolved + len(world.orbs) == len(DIRECTIONS)  # none lost: resolved or in the air


def test_past_the_limit_orbs_tunnel_and_are_still_counted_as_missed():
    level = _fastest_level(orb_radius=4.0)
    fast = LevelSpec(**{**level.__dict__, "orb_speed": 4 * level.tunnel_speed()})  # not validated: a crafted spec
    world = World(fast, np.random.default_rng(0))
    _launch(world, 4 * level.tunnel_speed())
    outside, resolved, _ = _fly(world, 900)
    assert world.escaped > 0  # the physics alone would lose them ...
    assert outside == 0 and resolved + len(world.orbs) == len(DIRECTIONS)  # ... the arena check counts each


def test_an_escaped_orb_costs_a_life_in_the_env():
    env = gym.make(orbcatch.ENV_ID, level=1, obs_type="state")
    env.reset(seed=0)
    world = env.unwrapped.world
    while not world.orbs:
        env.step(1)
    world.orbs[0].body.position = (-50.0, 200.0)  # through the left wall
    _, _, _, _, info = env.step(1)
    assert world.escaped == 1 and info["misses"] == 1 and info["lives"] == env.unwrapped.spec_level.lives - 1
