"""Writing episodes as GIF/MP4 files (imageio) -- shared by play, training and evaluation."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import imageio.v2 as imageio
import numpy as np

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
        imageio.mimsave(tmp, [np.asarray(f) for f in frames], duration=1000 / fps, loop=0)
    else:
        imageio.mimsave(tmp, [np.asarray(f) for f in frames], fps=fps)
    tmp.replace(path)
    return path
