"""What one evaluation GIF costs: drawing the Q-value panel and encoding 400 frames, the old layout
(frame + 150 px panel beside it, ``annotate``) against the TensorBoard-card one (``card_frame``),
and ``encode_gif`` (Pillow's fast octree) against imageio's own GIF writer (median cut).

    python -m benchmarks.eval_video [--frames 400] [--level 1]

Prints seconds and sizes; the frames are a level's ``rgb_array`` renders at the default 64x64
observation (256 px high), with fixed Q-values.
"""

from __future__ import annotations

import argparse
import io
import os
import time

import imageio.v2 as imageio
import numpy as np

from orbcatch.envs.orb_catch import ACTION_NAMES, OrbCatchEnv
from orbcatch.experiment.debug import annotate, card_frame
from orbcatch.experiment.video import encode_gif


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=400)
    parser.add_argument("--level", type=int, default=1)
    args = parser.parse_args(argv)
    env = OrbCatchEnv(level=args.level, obs_size=(64, 64), render_mode="rgb_array")
    env.reset(seed=0)
    frames = []
    for _ in range(args.frames):
        frames.append(env.render())
        env.step(int(env.action_space.sample()))
    q, names = [0.1, 0.5, -0.2], list(ACTION_NAMES)
    print(f"load average {os.getloadavg()[0]:.1f}; {args.frames} frames of {frames[0].shape}")
    for layout, draw in (("beside (annotate)", annotate), ("TensorBoard card (card_frame)", card_frame)):
        start = time.perf_counter()
        drawn = [draw(f, q, 1, names) for f in frames]
        drawn_s = time.perf_counter() - start
        gif = encode_gif(drawn)
        encode_s = time.perf_counter() - start - drawn_s
        start = time.perf_counter()
        buffer = io.BytesIO()
        imageio.mimsave(buffer, [np.asarray(f) for f in drawn], format="GIF", duration=50, loop=0)
        imageio_s = time.perf_counter() - start
        print(f"{layout:32s} {drawn[0].shape[1]}x{drawn[0].shape[0]} px: panel {drawn_s:.1f} s, "
              f"encode {encode_s:.1f} s, {len(gif) / 1e6:.2f} MB (imageio's writer: {imageio_s:.1f} s, "
              f"{len(buffer.getvalue()) / 1e6:.2f} MB)")


if __name__ == "__main__":
    main()
