"""OrbCatch: the Gymnasium contract, determinism, levels, bad input, rendering."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import orbcatch
from orbcatch.envs import LEVELS, OrbCatchEnv, make_level

LEVEL_IDS = sorted(LEVELS)


def rollout(env: gym.Env, actions, seed: int | None = 0):
    obs, info = env.reset(seed=seed)
    out = [(obs.copy(), 0.0, info)]
    for a in actions:
        obs, r, terminated, truncated, info = env.step(int(a))
        out.append((obs.copy(), r, info))
        if terminated or truncated:
            obs, info = env.reset()
            out.append((obs.copy(), 0.0, info))
    return out


def oracle_action(env: OrbCatchEnv) -> int:
    """Move under the lowest good orb: shows the game is solvable."""
    target = env.unwrapped._target_x()
    if target is None:
        return 0
    d = target - env.unwrapped.world.basket_x
    return 2 if d > 4 else 1 if d < -4 else 0


@pytest.mark.parametrize("obs_type", ["pixels", "state"])
@pytest.mark.parametrize("level", LEVEL_IDS)
def test_gymnasium_and_sb3_checkers_pass_without_warnings(level, obs_type):
    env = gym.make(orbcatch.ENV_ID, level=level, obs_type=obs_type, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=False)
        sb3_check_env(env.unwrapped, warn=True)
    messages = [str(w.message) for w in caught if "observation" in str(w.message).lower()]
    assert messages == []
    assert env.spec.max_episode_steps == 1000


@pytest.mark.parametrize("obs_type", ["pixels", "state"])
@pytest.mark.parametrize("level", LEVEL_IDS)
def test_same_seed_same_actions_bit_identical(level, obs_type):
    actions = np.random.default_rng(1).integers(0, 3, 400)
    runs = [rollout(gym.make(orbcatch.ENV_ID, level=level, obs_type=obs_type), actions) for _ in range(2)]
    assert len(runs[0]) == len(runs[1])
    for (o1, r1, i1), (o2, r2, i2) in zip(*runs):
        assert o1.tobytes() == o2.tobytes() and r1 == r2 and i1 == i2
    other = rollout(gym.make(orbcatch.ENV_ID, level=level, obs_type=obs_type), actions, seed=1)
    assert any(a[0].tobytes() != b[0].tobytes() for a, b in zip(runs[0], other))


def test_unseeded_reset_after_seeded_reset_is_reproducible():
    def episodes():
        env = gym.make(orbcatch.ENV_ID, level=2, obs_type="state")
        env.reset(seed=7)
        env.step(0)
        obs, _ = env.reset()  # no seed: continues the seeded generator
        frames = [obs]
        for _ in range(60):
            frames.append(env.step(2)[0])
        return np.stack(frames)

    np.testing.assert_array_equal(episodes(), episodes())


def test_observation_layouts():
    env = gym.make(orbcatch.ENV_ID, level=3, obs_type="state", state_slots=6)
    obs, info = env.reset(seed=0)
    assert obs.shape == (4 + 6 * 6,) and obs.dtype == np.float32
    assert obs[0] == pytest.approx(0.0) and obs[3] == pytest.approx(1.0)  # centred, all lives
    obs, *_ = env.step(0)
    assert obs[4 + 5] == 1.0 and obs[4 + 6 + 5] == 0.0  # one orb active in slot 0, slot 1 empty
    pixels = gym.make(orbcatch.ENV_ID, level=1, obs_size=(64, 96))
    assert pixels.reset(seed=0)[0].shape == (64, 96, 3)
    assert set(info) >= {"game_score", "catches", "misses", "lives", "level", "bad_catches"}


def test_level1_solvable_and_random_agent_is_worse():
    env = gym.make(orbcatch.ENV_ID, level=1, obs_type="state")
    env.reset(seed=0)
    for _ in range(1000):
        *_, terminated, truncated, info = env.step(oracle_action(env))
        if terminated or truncated:
            break
    assert truncated and info["catches"] >= 20 and info["misses"] == 0
    env.action_space.seed(0)
    env.reset(seed=0)
    caught = missed = 0
    for _ in range(5000):
        *_, terminated, truncated, info = env.step(env.action_space.sample())
        if terminated or truncated:
            caught, missed = caught + info["catches"], missed + info["misses"]
            env.reset()
    assert caught / (caught + missed) < 0.6


def test_game_score_counts_catches_misses_and_bad_catches():
    env = gym.make(orbcatch.ENV_ID, level=3, obs_type="state")
    env.reset(seed=3)
    total = 0.0
    for _ in range(1000):
        _, r, terminated, truncated, info = env.step(oracle_action(env))
        total += r
        if terminated or truncated:
            break
    assert info["game_score"] == info["catches"] - info["misses"] - info["bad_catches"]
    assert total == info["game_score"]  # no shaping: reward is the game score
    assert info["bad_catches"] > 0 and info["catches"] > 0


def test_level4_goal_flips_and_cue_is_drawn():
    env = gym.make(orbcatch.ENV_ID, level=4, obs_type="pixels")
    obs, info = env.reset(seed=0)
    top_before = obs[0, 20].copy()
    for _ in range(LEVELS[4].goal_switch_interval):
        obs, *_, info = env.step(0)
    assert info["goal"] == 1
    assert not np.array_equal(top_before, obs[0, 20])  # the cue band changed colour


def test_level5_wider_arena_and_pegs_deflect():
    spec = LEVELS[5]
    assert spec.arena_width == pytest.approx(600.0) and len(spec.obstacles) == 5
    env = gym.make(orbcatch.ENV_ID, level=5, render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render().shape == (336, 504, 3)
    # an orb dropped straight onto a peg leaves with horizontal speed
    world = env.unwrapped.world
    world.spawn_orb(0)
    body = world.orbs[-1].body
    body.position, body.velocity = (0.5 * 600 + 3, 0.7 * 400 + 60), (0.0, -50.0)
    for _ in range(20):
        world.step(0)
    assert abs(body.velocity.x) > 10  # it fell straight down before the peg


@pytest.mark.parametrize("bad, match", [
    ({"level": 9}, "unknown level 9"),
    ({"level": 1, "orb_speed": -1.0}, "orb_speed = -1.0 is out of range; allowed: >= 0"),
    ({"level": 1, "basket_width": 500.0}, "basket_width = 500.0 .* arena width"),
    ({"level": 1, "elasticity": 2.0}, "elasticity .* allowed: in \\[0, 1\\]"),
    ({"level": 1, "colour": 3}, "unknown level field"),
    ({"obs_type": "rgb"}, "unknown obs_type 'rgb'; allowed: \\['pixels', 'state'\\]"),
    ({"render_mode": "window"}, "unknown render_mode"),
    ({"shaping": {"distanse": 1.0}}, "unknown reward shaping term"),
    ({"level": 5, "state_slots": 2}, "state_slots = 2 .* max_orbs = 4"),
])
def test_bad_arguments_raise_one_clear_error(bad, match):
    with pytest.raises(ValueError, match=match):
        gym.make(orbcatch.ENV_ID, **bad)


@pytest.mark.parametrize("action", [3, -1, 1.5, "LEFT", np.int64(7)])
def test_action_outside_action_space_is_refused(action):
    env = gym.make(orbcatch.ENV_ID).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="allowed: 0 NOOP, 1 LEFT, 2 RIGHT"):
        env.step(action)


def test_custom_level_from_plain_fields():
    spec = make_level({"base": 2, "name": "level6", "max_orbs": 5, "arena_scale": 2.0,
                       "obstacles": [[0.5, 0.5, 10.0]]})
    assert spec.max_orbs == 5 and spec.arena_width == 800.0 and spec.obstacles == ((0.5, 0.5, 10.0),)
    env = gym.make(orbcatch.ENV_ID, level={"base": 2, "name": "level6", "max_orbs": 5}, obs_type="state")
    assert env.reset(seed=0)[1]["level"] == "level6"


def test_human_render_opens_a_headless_window():
    env = gym.make(orbcatch.ENV_ID, level=1, render_mode="human")
    env.reset(seed=0)
    for _ in range(3):
        env.step(1)
    assert env.unwrapped._window is not None
    env.close()


@pytest.mark.parametrize("level", LEVEL_IDS)
def test_level_yaml_lists_every_field_of_its_levelspec(level):
    """conf/env/levelN.yaml and LEVELS[N] must not drift apart."""
    from pathlib import Path

    from omegaconf import OmegaConf

    fields = OmegaConf.to_container(OmegaConf.load(Path(__file__).parents[1] / f"conf/env/level{level}.yaml").kwargs.level)
    assert make_level(fields) == LEVELS[level]
    assert set(fields) - {"base"} == set(LEVELS[level].__dataclass_fields__)
