"""The top-down camera: the table, the object and the fingers as an RGB image (numpy + Pillow).

The object is drawn in one pure colour (``OBJECT_RGB``) so the vision features (``vision.py``) can
segment it by colour, as the slides' pre-processed camera images do. The image's row 0 is the far
edge of the table (world ``y`` up, image rows down).
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from orbcatch.grasping.hand import Hand, to_world
from orbcatch.grasping.shapes import ObjectSpec

TABLE_RGB = (214, 200, 170)
OBJECT_RGB = (200, 30, 30)
FINGER_RGB = (30, 70, 200)
PALM_RGB = (90, 90, 90)


class Camera:
    """Pixels of a ``view`` x ``view`` cm square of the table centred at ``centre``."""

    def __init__(self, size: int = 84, view: float = 30.0, centre: tuple[float, float] = (0.0, 0.0)) -> None:
        self.size, self.view, self.centre = size, view, np.asarray(centre, float)
        self.scale = size / view  # pixels per cm

    def pixel(self, xy: np.ndarray) -> tuple[float, float]:
        """(column, row) of a world point."""
        u = (xy[0] - self.centre[0]) * self.scale + self.size / 2
        v = self.size / 2 - (xy[1] - self.centre[1]) * self.scale
        return float(u), float(v)

    def world(self, col: float, row: float) -> np.ndarray:
        """The world point at pixel (col, row): the inverse of :meth:`pixel`."""
        return np.array([(col - self.size / 2) / self.scale + self.centre[0],
                         (self.size / 2 - row) / self.scale + self.centre[1]])


def draw_object(draw: ImageDraw.ImageDraw, cam: Camera, spec: ObjectSpec, pose: tuple[float, float, float],
                fill: tuple[int, int, int] = OBJECT_RGB) -> None:
    for part in spec.parts:
        if part[0] == "poly":
            draw.polygon([cam.pixel(to_world(pose, np.asarray(v))) for v in part[1]], fill=fill)
        else:
            u, v = cam.pixel(to_world(pose, np.asarray(part[1])))
            r = part[2] * cam.scale
            draw.ellipse([u - r, v - r, u + r, v + r], fill=fill)


def render(cam: Camera, spec: ObjectSpec, object_pose: tuple[float, float, float], hand: Hand | None = None,
           hand_pose: tuple[float, float, float] | None = None, spread: float = 0.0,
           fingers: list[tuple[float, float]] | None = None) -> np.ndarray:
    """(size, size, 3) uint8: the table, the object, and (if given) the palm's rails and the fingertips.

    ``fingers``: world fingertip positions (from a simulated closing); default: the open hand's.
    """
    image = Image.new("RGB", (cam.size, cam.size), TABLE_RGB)
    draw = ImageDraw.Draw(image)
    draw_object(draw, cam, spec, object_pose)
    if hand is not None and hand_pose is not None:
        rails = hand.rails(spread)
        centre = cam.pixel(np.asarray(hand_pose[:2]))
        tips = fingers or [tuple(to_world(hand_pose, open_pos)) for open_pos, _ in rails]
        for tip in tips:
            draw.line([centre, cam.pixel(np.asarray(tip))], fill=PALM_RGB, width=1)
        r = max(1.0, hand.finger_radius * cam.scale)
        for tip in tips:
            u, v = cam.pixel(np.asarray(tip))
            draw.ellipse([u - r, v - r, u + r, v + r], fill=FINGER_RGB)
    return np.asarray(image, dtype=np.uint8)


def object_mask(frame: np.ndarray) -> np.ndarray:
    """(H, W) bool: the pixels of the object's colour (the camera's segmentation)."""
    f = frame.astype(np.int16)
    return (np.abs(f - np.array(OBJECT_RGB, np.int16)).sum(axis=-1) < 60)
