"""Random-shift augmentation (DrQ, orbcatch/dqn/augment.py): the formula, the replay hook, the refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orbcatch.dqn.augment import make_augment, random_shift
from orbcatch.dqn.replay import ReplayMemory
from orbcatch.errors import ConfigError
from orbcatch.training import train


def shifted_by_hand(image: np.ndarray, dy: int, dx: int, pad: int) -> np.ndarray:
    """aug(s)[c, y, x] = s[c, clip(y + dy - pad), clip(x + dx - pad)], written as two index arrays."""
    h, w = image.shape[-2:]
    ys = np.clip(np.arange(h) + dy - pad, 0, h - 1)
    xs = np.clip(np.arange(w) + dx - pad, 0, w - 1)
    return image[..., ys[:, None], xs[None, :]]


def test_each_image_is_its_frame_stack_shifted_by_the_drawn_offset():
    rng = np.random.default_rng(3)
    images = rng.integers(0, 256, (16, 4, 12, 10), dtype=np.uint8)
    out = random_shift(images, 2, np.random.default_rng(7))
    draws = np.random.default_rng(7)
    dy, dx = draws.integers(0, 5, 16), draws.integers(0, 5, 16)
    for i in range(16):
        np.testing.assert_array_equal(out[i], shifted_by_hand(images[i], dy[i], dx[i], 2))
    assert out.dtype == np.uint8 and out.shape == images.shape
    moved = [i for i in range(16) if (dy[i], dx[i]) != (2, 2)]
    assert moved and all(not np.array_equal(out[i], images[i]) for i in moved)


def test_a_single_bright_pixel_moves_by_at_most_pad():
    images = np.zeros((200, 1, 9, 9), dtype=np.uint8)
    images[:, 0, 4, 4] = 255
    out = random_shift(images, 3, np.random.default_rng(0))
    ys, xs = np.nonzero(out[:, 0] == 255)[1:]
    assert len(ys) == 200  # the pixel stays in the frame: one per image
    assert set(ys - 4) == set(range(-3, 4)) and set(xs - 4) == set(range(-3, 4))


def test_the_replay_memory_shifts_samples_but_keeps_its_frames():
    mem = ReplayMemory(64, (4, 8, 8), np.uint8, frame_stack=4, seed=0,
                       augment=make_augment("random_shift", 2, (4, 8, 8)))
    plain = ReplayMemory(64, (4, 8, 8), np.uint8, frame_stack=4, seed=0)
    rng = np.random.default_rng(1)
    obs = rng.integers(0, 256, (1, 4, 8, 8), dtype=np.uint8)
    for _ in range(40):
        nxt = np.concatenate([obs[:, 1:], rng.integers(0, 256, (1, 1, 8, 8), dtype=np.uint8)], axis=1)
        for m in (mem, plain):
            m.add(obs, np.array([1]), np.array([0.5]), nxt, np.array([False]), np.array([False]))
        obs = nxt
    np.testing.assert_array_equal(mem.frames, plain.frames)
    batch = mem.sample(32)
    true = plain._stack(batch.indices // 1, np.zeros(32, dtype=np.int64))  # the unshifted stacks
    matches = [any(np.array_equal(batch.obs[i], shifted_by_hand(true[i], dy, dx, 2))
                   for dy in range(5) for dx in range(5)) for i in range(32)]
    assert all(matches)
    assert sum(not np.array_equal(batch.obs[i], true[i]) for i in range(32)) >= 24  # 24/25 offsets move it


@pytest.mark.parametrize("name, pad, shape, match", [
    ("flip", 4, (4, 64, 64), r"agent.augment = 'flip' is unknown; allowed: \[None, 'random_shift'\]"),
    ("random_shift", 4, (8,), "observations have shape .8,.; allowed: agent.augment=null"),
    ("random_shift", 0, (4, 64, 64), r"agent.augment_pad = 0; allowed: an integer in \[1, 63\]"),
])
def test_bad_augment_settings_are_refused(name, pad, shape, match):
    with pytest.raises(ConfigError, match=match):
        make_augment(name, pad, shape)


def test_a_pixel_run_with_random_shift(tmp_path, compose_cfg):
    overrides = ["env=level1", "total_steps=300", "agent.learning_starts=100", "agent.buffer_size=500",
                 "eval.every_steps=0", "eval.episodes=1", "checkpoint.every_steps=0", "progress=false",
                 "torch_threads=1", "env.max_episode_steps=100", "eval.video=false", "agent.augment=random_shift"]
    train(compose_cfg(overrides, tmp_path))
    assert json.loads((tmp_path / "eval.json").read_text())["env_steps"] == 300


def test_random_shift_on_a_state_vector_is_refused_before_training(tmp_path, compose_cfg, tiny_cartpole):
    with pytest.raises(ConfigError, match="agent.augment = 'random_shift' shifts images"):
        train(compose_cfg(tiny_cartpole + ["agent.augment=random_shift"], tmp_path))
    assert not (tmp_path / "eval.json").exists() and not (tmp_path / "checkpoints").exists()


def test_the_shift_crops_level_4s_cue_band_from_a_third_of_the_frames_and_keep_rows_keeps_it():
    """Level 4's band is the top 2 rows of an 84x84 frame: with pad 4 the offsets dy = 6, 7, 8 (3 of
    9) crop it off; ``keep_rows=2`` puts those rows back, and every other row is the plain shift."""
    import gymnasium as gym

    from orbcatch.envs.render import ORB_COLOURS

    env = gym.make("orbcatch/OrbCatch-v0", level=4).unwrapped
    env.reset(seed=0)
    gray = np.asarray(env._observation() @ np.array([0.299, 0.587, 0.114]), dtype=np.uint8)
    band = gray[0, 40]
    assert (gray[:2] == band).all() and not (gray[2, 5:-5] == band).any()  # the band: 2 rows
    frames = np.repeat(gray[None, None], 900, axis=0)  # (900, 1, 84, 84)
    plain = random_shift(frames, 4, np.random.default_rng(0))
    kept = random_shift(frames, 4, np.random.default_rng(0), keep_rows=2)
    no_band = ~(plain[:, 0, :2, 40] == band).any(axis=1)
    assert abs(no_band.mean() - 3 / 9) < 0.05
    assert (kept[:, 0, :2] == band).all()
    assert np.array_equal(kept[:, :, 2:], plain[:, :, 2:])
    assert tuple(ORB_COLOURS[0]) == tuple(env._observation()[0, 40])
    with pytest.raises(ConfigError, match=r"agent.augment_keep_rows = 84; allowed: an integer in \[0, 83\]"):
        make_augment("random_shift", 4, (4, 84, 84), keep_rows=84)
    assert make_augment(None, 4, (12,), keep_rows=2) is None  # no shift (a state vector): nothing to keep
