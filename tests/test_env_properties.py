"""Property-based: random levels, seeds and action sequences never break the env's contract."""

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import orbcatch
from orbcatch.envs.levels import make_level
from orbcatch.errors import ConfigError

levels = st.fixed_dictionaries({
    "base": st.integers(1, 5),
    "max_orbs": st.integers(1, 6),
    "orb_speed": st.floats(0, 400),
    "orb_vx_max": st.floats(0, 300),
    "elasticity": st.floats(0, 1),
    "bad_orb_prob": st.floats(0, 1),
    "goal_switch_interval": st.integers(0, 50),
    "arena_scale": st.floats(1.0, 2.5),
    "spawn_interval": st.integers(1, 20),
})


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(level=levels, seed=st.integers(0, 2**31 - 1), obs_type=st.sampled_from(["pixels", "state"]),
       actions=st.lists(st.integers(0, 2), min_size=1, max_size=300))
def test_random_levels_seeds_and_actions(level, seed, obs_type, actions):
    if not _within_speed_limit(level):  # a level whose orbs could cross a wall in one sub-step is refused, with one line
        with pytest.raises(ConfigError, match=r"orbs can reach \d+ units/s .* allowed: substep_dt <="):
            gym.make(orbcatch.ENV_ID, level=level, obs_type=obs_type, obs_size=(48, 48))
        return
    env = gym.make(orbcatch.ENV_ID, level=level, obs_type=obs_type, obs_size=(48, 48))
    obs, info = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    score = 0
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        assert env.observation_space.contains(obs)
        assert np.isfinite(reward)
        world = env.unwrapped.world
        assert all(0 <= x <= world.width and 0 <= y <= world.height for x, y, _, _ in world.orb_states())
        score += info["score"]
        if terminated or truncated:
            break
    assert info["game_score"] == score == info["catches"] - info["misses"] - info["bad_catches"]
    assert info["lives"] == env.unwrapped.spec_level.lives - info["misses"]
    assert terminated == (info["lives"] == 0)


def _within_speed_limit(level: dict) -> bool:
    """The limit by hand: sqrt(v0^2 + vx^2 + 2 g H) + basket speed <= (r + wall / 2) / sub-step."""
    base = make_level(level["base"])
    v = np.sqrt(level["orb_speed"] ** 2 + level["orb_vx_max"] ** 2 + 2 * base.gravity * 400.0) + base.basket_max_speed
    return v <= (base.orb_radius + 2.0) / base.substep_dt
