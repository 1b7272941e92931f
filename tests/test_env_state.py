"""Issue 14, item 3: the OrbCatch game as plain data, so a resumed run goes on inside its episode.

An env restored from ``get_state()`` into another env (reset with another seed) continues with the
same observations, rewards and infos as the original, step for step."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import orbcatch
from orbcatch.experiment.checkpoint import from_plain, to_plain
from orbcatch.experiment.envstate import restore, snapshot


def _run(env, actions):
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(int(a))
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return out


def _same(a, b):
    assert len(a) == len(b)
    for (o1, r1, te1, tr1, i1), (o2, r2, te2, tr2, i2) in zip(a, b):
        np.testing.assert_array_equal(o1, o2)
        assert (r1, te1, tr1) == (r2, te2, tr2) and i1 == i2


@pytest.mark.parametrize("level", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("obs_type", ["state", "pixels"])
def test_a_restored_game_continues_step_for_step(level, obs_type):
    rng = np.random.default_rng(level)
    kw = dict(level=level, obs_type=obs_type, obs_size=(48, 48), shaping={"backstep": 0.1})
    original = gym.make(orbcatch.ENV_ID, **kw).unwrapped
    original.reset(seed=level)
    prefix = _run(original, rng.integers(0, 3, 40))  # mid-episode
    while not original.world.orbs:  # with an orb in the air
        prefix += _run(original, [1])
    assert not prefix[-1][2] and not prefix[-1][3]  # not over yet
    state = from_plain(to_plain(original.get_state()))  # as a checkpoint stores it
    assert len(state["world"]["orbs"]) >= 1
    actions = rng.integers(0, 3, 200)
    copy = gym.make(orbcatch.ENV_ID, **kw).unwrapped
    copy.reset(seed=999)
    copy.set_state(state)
    _same(_run(original, actions), _run(copy, actions))


def test_the_run_loops_snapshot_now_captures_an_orbcatch_vector_env():
    make = lambda: gym.make(orbcatch.ENV_ID, level=2, obs_type="state")  # noqa: E731
    envs = gym.vector.SyncVectorEnv([make, make])
    obs, _ = envs.reset(seed=0)
    for _ in range(60):
        obs, *_ = envs.step(np.array([1, 2]))
    snap = snapshot(envs, obs)
    assert snap is not None  # before: None (the base env held a pymunk space), and new episodes began
    after = [envs.step(np.array([a, 2 - a]))[0] for a in (0, 1, 2, 1, 0) * 8]
    fresh = gym.vector.SyncVectorEnv([make, make])
    fresh.reset(seed=123)
    np.testing.assert_array_equal(restore(fresh, snap), obs)
    again = [fresh.step(np.array([a, 2 - a]))[0] for a in (0, 1, 2, 1, 0) * 8]
    np.testing.assert_array_equal(np.array(after), np.array(again))
