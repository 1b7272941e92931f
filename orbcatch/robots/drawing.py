"""Draw a planar pymunk world into an RGB array (PIL), and write frames as a GIF."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pymunk
from PIL import Image, ImageDraw


def draw_space(space: pymunk.Space, centre_x: float = 0.0, size: tuple[int, int] = (320, 200),
               scale: float = 250.0, floor_px: int = 30, extra=None) -> np.ndarray:
    """(H, W, 3) uint8 of every shape in ``space``; the camera follows ``centre_x`` (m).
    ``extra(draw, to_px)`` may add lines of its own (obstacles, targets)."""
    w, h = size
    image = Image.new("RGB", size, (235, 240, 245))
    draw = ImageDraw.Draw(image)

    def to_px(p) -> tuple[float, float]:
        return (w / 2 + (p[0] - centre_x) * scale, h - floor_px - p[1] * scale)

    for k in range(-20, 21):  # ground marks every 0.1 m, so that motion is visible
        x = round(centre_x, 1) + 0.1 * k
        draw.line([to_px((x, 0)), to_px((x, -0.03))], fill=(150, 150, 150))
    for shape in space.shapes:
        body = shape.body
        if isinstance(shape, pymunk.Segment):
            a, b = body.local_to_world(shape.a), body.local_to_world(shape.b)
            colour = (90, 90, 90) if body.body_type == pymunk.Body.STATIC else (40, 90, 200)
            draw.line([to_px(a), to_px(b)], fill=colour, width=max(1, int(2 * shape.radius * scale)))
        elif isinstance(shape, pymunk.Circle):
            c = to_px(body.local_to_world(shape.offset))
            r = shape.radius * scale
            draw.ellipse([c[0] - r, c[1] - r, c[0] + r, c[1] + r], fill=(20, 20, 20))
        elif isinstance(shape, pymunk.Poly):
            pts = [to_px(body.local_to_world(v)) for v in shape.get_vertices()]
            draw.polygon(pts, fill=(220, 120, 40), outline=(120, 60, 20))
    if extra is not None:
        extra(draw, to_px)
    return np.asarray(image)


def write_gif(frames: list[np.ndarray], path: Path | str, fps: int = 25) -> None:
    """The run's GIF through the project's one writer (orbcatch/experiment/video.py: fast palette,
    frame duration in ms, written through a .part file)."""
    from orbcatch.experiment.video import write_video

    write_video(frames, Path(path), fps=fps)
