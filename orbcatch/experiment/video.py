"""Writing episodes as GIF/MP4 files (imageio) -- shared by play, training and evaluation.

``encode_gif`` gives the GIF's bytes once; training writes them to ``eval.gif`` and hands the
same bytes to TensorBoard (``RunLogger.gif``), instead of encoding the episode twice.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
from PIL import Image

VIDEO_SUFFIXES = (".gif", ".mp4")


def write_video(frames: Sequence[np.ndarray], path: str | Path, fps: int = 20) -> Path:
    """Write ``frames`` ((H, W, 3) uint8) to ``path``: a GIF, or an MP4 if imageio-ffmpeg is there."""
    path = Path(path)
    if path.suffix not in VIDEO_SUFFIXES:
        raise ValueError(f"video file {str(path)!r}: unknown suffix; allowed: {list(VIDEO_SUFFIXES)}")
    if not frames:
        raise ValueError("write_video: no frames to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".part" + path.suffix)
    if path.suffix == ".gif":
        tmp.write_bytes(encode_gif(frames, fps))
    else:
        imageio.mimsave(tmp, [np.asarray(f) for f in frames], fps=fps)
    tmp.replace(path)
    return path


def encode_gif(frames: Sequence[np.ndarray], fps: int = 20) -> bytes:
    """The animated GIF of ``frames`` ((H, W, 3) uint8), looping, as bytes."""
    if not frames:
        raise ValueError("encode_gif: no frames to encode")
    # each frame to a 256-colour palette by Pillow's fast octree: ~4x faster than the median cut
    # that imageio's GIF writer applies, and the game's flat colours survive it unchanged
    # (tests/test_video.py); what was a minute at the end of a run under load is seconds
    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)).quantize(256, Image.Quantize.FASTOCTREE)
              for f in frames]
    buffer = io.BytesIO()
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], duration=round(1000 / fps),
                   loop=0)
    return buffer.getvalue()


def write_bytes(data: bytes, path: str | Path) -> Path:
    """``data`` to ``path`` through a ``.part`` file, so that a kill never leaves half a file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".part" + path.suffix)
    tmp.write_bytes(data)
    tmp.replace(path)
    return path
