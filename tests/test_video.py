"""The GIF writer: what it encodes is what was drawn (the game's colours exactly, the card's text
within a palette step), with the frame count and timing asked for."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np
import pytest

from orbcatch.envs.orb_catch import ACTION_NAMES, OrbCatchEnv
from orbcatch.experiment.debug import card_frame
from orbcatch.experiment.video import encode_gif, write_video


def game_frames(level: int, n: int) -> list[np.ndarray]:
    env = OrbCatchEnv(level=level, obs_size=(64, 64), render_mode="rgb_array")
    env.reset(seed=0)
    frames = []
    for t in range(n):
        frames.append(env.render())
        env.step(t % 3)
    return frames


def decoded(data: bytes) -> np.ndarray:
    return iio.imread(data, index=None, extension=".gif")[..., :3]  # (frames, H, W, 3)


@pytest.mark.parametrize("level", [3, 5])
def test_the_game_frames_come_back_from_the_gif_pixel_for_pixel(level):
    frames = game_frames(level, 12)
    assert all(len(np.unique(f.reshape(-1, 3), axis=0)) <= 256 for f in frames)  # a palette can hold them
    back = decoded(encode_gif(frames, fps=20))
    assert back.shape == (12, *frames[0].shape)
    assert all(np.array_equal(b, f) for b, f in zip(back, frames))


def test_the_q_value_card_comes_back_within_a_few_levels_of_grey():
    frames = [card_frame(f, [0.1, 0.5, -0.2], 1, list(ACTION_NAMES)) for f in game_frames(1, 6)]
    back = decoded(encode_gif(frames))
    error = np.abs(back.astype(int) - np.stack(frames).astype(int))
    assert back.shape == (6, *frames[0].shape)
    assert np.mean(error) < 1.0 and np.percentile(error, 99.9) <= 24  # anti-aliased text edges: nearest palette entry


def test_write_video_writes_encode_gifs_bytes_and_the_frame_duration(tmp_path):
    frames = game_frames(1, 5)
    path = write_video(frames, tmp_path / "run" / "episode.gif", fps=25)
    assert path.read_bytes() == encode_gif(frames, fps=25)
    assert not list(path.parent.glob("*.part*"))  # written through a .part file, renamed
    assert iio.immeta(path.read_bytes(), index=0, extension=".gif")["duration"] == 40  # ms per frame
    with pytest.raises(ValueError, match="no frames"):
        encode_gif([])
