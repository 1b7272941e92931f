"""Replay memory: rebuilt stacks equal what a naive buffer stores; n-step; PER; memory checks."""

from __future__ import annotations

import numpy as np
import pytest

from orbcatch.dqn.replay import ReplayMemory, bytes_needed
from orbcatch.dqn.sum_tree import SumTree
from orbcatch.envs.preprocessing import make_env
from orbcatch.errors import ConfigError


def fill_with_naive_copy(memory: ReplayMemory, n_envs: int, steps: int, seed: int = 0):
    """Drive real OrbCatch envs (gray 42x42, stack 4, random short episodes) into ``memory``,
    and keep what a naive buffer would store: a full copy of (s, a, r, s', term) per slot."""
    rng = np.random.default_rng(seed)
    envs = [make_env("orbcatch/OrbCatch-v0", {"level": 2, "obs_size": [42, 42]},
                     max_episode_steps=int(rng.integers(5, 12)),
                     preprocess={"grayscale": True, "frame_stack": 4}) for _ in range(n_envs)]
    obs = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    naive = {}
    for _ in range(steps):
        actions = rng.integers(0, 3, n_envs)
        results = [e.step(int(a)) for e, a in zip(envs, actions)]
        next_obs = np.stack([r[0] for r in results])
        rewards = np.array([r[1] for r in results], dtype=np.float32)
        term = np.array([r[2] for r in results])
        trunc = np.array([r[3] for r in results]) | (rng.random(n_envs) < 0.05)  # early cuts too
        for c in range(n_envs):
            naive[(int(memory.pos[c]), c)] = (obs[c].copy(), actions[c], rewards[c], next_obs[c].copy(), term[c])
        memory.add(obs, actions, rewards, next_obs, term, trunc)
        for c in np.flatnonzero(term | trunc):
            next_obs[c] = envs[c].reset()[0]
        obs = next_obs
    return naive


@pytest.mark.parametrize("n_envs", [1, 3])
def test_rebuilt_stacks_equal_naive_buffer_across_episode_starts_and_wraparound(n_envs):
    memory = ReplayMemory(60 * n_envs, (4, 42, 42), np.uint8, n_envs=n_envs, frame_stack=4)
    naive = fill_with_naive_copy(memory, n_envs, steps=150)  # wraps the 60-slot ring twice
    assert memory.written.min() > memory.cap
    assert memory.sampleable.sum() > 40 * n_envs
    batch = memory.sample(4000)  # with replacement: every sampleable slot, many times over
    rows, cols = batch.indices // n_envs, batch.indices % n_envs
    assert len(np.unique(batch.indices)) == memory.sampleable.sum()  # all of them were checked
    episode_starts = 0
    for b, (r, c) in enumerate(zip(rows, cols)):
        obs, action, reward, next_obs, term = naive[(int(r), int(c))]
        np.testing.assert_array_equal(batch.obs[b], obs)
        np.testing.assert_array_equal(batch.next_obs[b], next_obs)
        assert batch.actions[b] == action and batch.rewards[b] == reward
        assert batch.dones[b] == float(term) and batch.discounts[b] == pytest.approx(0.99)
        episode_starts += memory.t[r, c] < 3
    assert episode_starts > 40  # stacks padded at episode starts were among those checked


def test_bytes_per_transition_is_about_one_frame():
    memory = ReplayMemory(1000, (4, 84, 84), np.uint8, frame_stack=4)
    assert 84 * 84 <= memory.bytes_per_transition < 84 * 84 + 64  # ~7 KB; SB3 stores 2 x 28 KB
    assert memory.frames.nbytes == 1000 * 84 * 84


def test_n_step_returns_against_hand_computation():
    memory = ReplayMemory(50, (3,), np.float32, n_step=3, gamma=0.5)
    rewards = [1.0, 2.0, 4.0, 8.0, 16.0]
    terminated = [False, False, False, True, False]  # the episode terminates on the 4th step
    for t, (r, d) in enumerate(zip(rewards[:4], terminated[:4])):
        obs, nxt = np.full((1, 3), t, np.float32), np.full((1, 3), t + 1, np.float32)
        memory.add(obs, np.array([t % 3]), np.array([r]), nxt, np.array([d]), np.array([False]))
    for t in (10, 11):  # two steps of the next episode: slots 2 and 3 now have their 3 successors stored
        memory.add(np.full((1, 3), t, np.float32), np.array([0]), np.array([16.0]), np.full((1, 3), t + 1, np.float32),
                   np.array([False]), np.array([False]))
    b = memory.sample(200)
    # (G, gamma^m, done, s') of each start slot; slot 0: 1 + .5*2 + .25*4 = 3, bootstrap from s_3
    # with .5^3, not terminated; the others end at the termination, s_4 the final state
    expected = {0: (3.0, 0.125, 0.0, 3.0), 1: (2 + 0.5 * 4 + 0.25 * 8, 0.125, 1.0, 4.0),
                2: (4 + 0.5 * 8, 0.25, 1.0, 4.0), 3: (8.0, 0.5, 1.0, 4.0)}
    assert set(b.indices.tolist()) == set(expected)
    want = np.array([expected[i] for i in b.indices.tolist()])
    np.testing.assert_allclose(b.rewards, want[:, 0])
    np.testing.assert_allclose(b.discounts, want[:, 1])
    np.testing.assert_array_equal(b.dones, want[:, 2])
    np.testing.assert_array_equal(b.next_obs[:, 0], want[:, 3])


def test_truncation_keeps_the_bootstrap_and_final_state():
    memory = ReplayMemory(20, (2,), np.float32)
    memory.add(np.zeros((1, 2)), np.array([1]), np.array([1.0]), np.ones((1, 2)), np.array([False]), np.array([True]))
    memory.add(np.full((1, 2), 5.0), np.array([2]), np.array([0.0]), np.full((1, 2), 6.0),
               np.array([False]), np.array([False]))
    assert not memory.sampleable[1, 0]  # the final-state slot is never a transition start
    b = memory.sample(8)
    assert (b.indices == 0).all()  # the only transition: (0, 0) -> (1, 1), truncated
    assert (b.dones == 0.0).all() and (b.rewards == 1.0).all()  # truncated: the bootstrap stays
    np.testing.assert_array_equal(b.next_obs, np.ones((8, 2)))  # the final observation, not the reset one


def test_sampling_only_returns_sampleable_slots():
    memory = ReplayMemory(60, (4, 42, 42), np.uint8, frame_stack=4, seed=3)
    fill_with_naive_copy(memory, 1, steps=80)
    batch = memory.sample(256)
    rows, cols = batch.indices // 1, batch.indices % 1
    assert memory.sampleable[rows, cols].all()
    assert len(np.unique(batch.indices)) > 30


def test_prioritized_sampling_follows_priorities():
    memory = ReplayMemory(100, (2,), np.float32, prioritized=True, alpha=1.0, seed=0)
    for t in range(11):
        memory.add(np.full((1, 2), t), np.array([0]), np.array([0.0]), np.full((1, 2), t + 1),
                   np.array([False]), np.array([False]))
    idx = np.flatnonzero(memory.sampleable[:, 0])
    assert len(idx) == 10
    memory.update_priorities(idx, np.where(idx == 4, 9.0, 1.0) - 1e-6)
    batch = memory.sample(20000, beta=1.0)
    share = np.mean(batch.indices == 4)
    assert share == pytest.approx(9 / 18, abs=0.02)  # p = 9 / (9 + 9 * 1)
    w4, w0 = batch.weights[batch.indices == 4][0], batch.weights[batch.indices == 0][0]
    assert w4 / w0 == pytest.approx(1 / 9, rel=1e-4)  # (N P)^-beta, normalised by the max


def test_sum_tree_totals_and_draws():
    tree = SumTree(5)
    tree.update(np.arange(5), np.array([1.0, 0.0, 3.0, 0.0, 4.0]))
    assert tree.total == 8.0
    draws = tree.sample(8000, np.random.default_rng(0))
    np.testing.assert_allclose(np.bincount(draws, minlength=5) / 8000, [1 / 8, 0, 3 / 8, 0, 4 / 8], atol=0.02)


def test_memory_that_would_not_fit_is_refused_before_allocating():
    with pytest.raises(ConfigError, match="needs .* GiB .* allowed: a smaller agent.buffer_size"):
        ReplayMemory(10**9, (4, 84, 84), np.uint8, frame_stack=4)
    assert bytes_needed(10**6, (4, 84, 84), np.uint8, 4) < 7.2e9


def test_sampling_an_empty_memory_is_refused():
    memory = ReplayMemory(20, (2,), np.float32)
    assert not memory.can_sample(1)
    with pytest.raises(ValueError, match="no sampleable transition yet"):
        memory.sample(4)
