"""A fast numpy rasteriser for OrbCatch: world -> (H, W, 3) uint8, no display needed.

Speed matters (the raw env must run at >= 20k steps/s), so everything is prepared once:

* the static scene (walls, floor, pegs, and the goal cue band for each goal colour) is
  drawn into background images that are copied into a preallocated frame each step;
* each moving thing (orb, basket) is a *sprite*: the flat indices of its pixels in the
  frame, so drawing it is one fancy-index assignment at an offset.

Walls, floor and ceiling keep every sprite inside the frame, so a sprite is never clipped;
its corner is only clamped to the frame as a safety net (a pixel of rounding at the
walls).  The world's y axis points up; row 0 of the frame is the top of the arena.
"""

from __future__ import annotations

import numpy as np

from orbcatch.envs.levels import LevelSpec
from orbcatch.envs.physics import BASKET_FLOOR_GAP, BASKET_HEIGHT, CUE_BAND, WALL_THICKNESS

BACKGROUND = (18, 18, 30)
WALL = (110, 110, 120)
PEG = (150, 150, 160)
BASKET = (90, 200, 255)
ORB_COLOURS = ((255, 220, 60), (210, 40, 200))  # colour 0 (bright), colour 1 (dark in gray)


def ellipse_mask(rx: float, ry: float) -> np.ndarray:
    """Boolean (2*ceil(ry)+1, 2*ceil(rx)+1) mask of an ellipse with radii rx, ry pixels."""
    rx, ry = max(rx, 0.5), max(ry, 0.5)
    ys = np.arange(-int(np.ceil(ry)), int(np.ceil(ry)) + 1)[:, None] / ry
    xs = np.arange(-int(np.ceil(rx)), int(np.ceil(rx)) + 1)[None, :] / rx
    mask = xs**2 + ys**2 <= 1.0
    mask[mask.shape[0] // 2, mask.shape[1] // 2] = True  # never vanish at tiny sizes
    return mask


class Sprite:
    """A mask drawn by one fancy-index assignment into a C-contiguous (H, W, 3) frame."""

    def __init__(self, mask: np.ndarray, colour: tuple[int, int, int], frame_width: int) -> None:
        rows, cols = np.nonzero(mask)
        pixel = rows * frame_width + cols  # flat pixel index relative to the top-left corner
        self.index = (pixel[:, None] * 3 + np.arange(3)).ravel()
        self.colour = np.tile(np.asarray(colour, dtype=np.uint8), len(pixel))
        self.h, self.w = mask.shape
        self.frame_width = frame_width

    def draw(self, flat_frame: np.ndarray, row: int, col: int) -> None:
        """Draw with the mask's top-left corner at (row, col) of the frame."""
        flat_frame[self.index + (row * self.frame_width + col) * 3] = self.colour


class Rasteriser:
    """Draws one arena into a preallocated frame of ``size = (height, width)`` pixels."""

    def __init__(self, spec: LevelSpec, world_width: float, world_height: float,
                 size: tuple[int, int]) -> None:
        self.h, self.w = int(size[0]), int(size[1])
        self.sx, self.sy = self.w / world_width, self.h / world_height  # pixels per world unit
        self.world_height, self.spec = world_height, spec
        orb_mask = ellipse_mask(spec.orb_radius * self.sx, spec.orb_radius * self.sy)
        basket_mask = self._basket_mask()
        self.frame = np.zeros((self.h, self.w, 3), dtype=np.uint8)
        self.flat = self.frame.reshape(-1)  # a view: sprites write through it
        self.orbs = [Sprite(orb_mask, c, self.w) for c in ORB_COLOURS]
        self.basket = Sprite(basket_mask, BASKET, self.w)
        self.basket_row = min(self._row(BASKET_FLOOR_GAP + BASKET_HEIGHT), self.h - basket_mask.shape[0])
        self.backgrounds = {goal: self._draw_background(world_width, goal) for goal in (None, 0, 1)}

    def _row(self, y: float) -> int:
        return int((self.world_height - y) * self.sy)

    def _basket_mask(self) -> np.ndarray:
        """A U shape: bottom bar and two side walls, BASKET_HEIGHT high."""
        rows = max(2, self._row(BASKET_FLOOR_GAP) - self._row(BASKET_FLOOR_GAP + BASKET_HEIGHT) + 1)
        cols = max(3, int(round(self.spec.basket_width * self.sx)) + 1)
        side, bottom = max(1, round(3 * self.sx)), max(1, round(4 * self.sy))
        mask = np.zeros((rows, cols), dtype=bool)
        mask[-bottom:], mask[:, :side], mask[:, -side:] = True, True, True
        return mask

    def _draw_background(self, world_width: float, goal: int | None) -> np.ndarray:
        bg = view = np.zeros_like(self.frame)
        view[:] = BACKGROUND
        t_x = max(1, round(WALL_THICKNESS * self.sx / 2))
        t_y = max(1, round(WALL_THICKNESS * self.sy / 2))
        view[:, :t_x], view[:, -t_x:], view[-t_y:, :] = WALL, WALL, WALL
        if goal is not None:
            view[: max(1, round(CUE_BAND * self.sy * 0.6))] = ORB_COLOURS[goal]
        flat = bg.reshape(-1)
        for x_frac, y_frac, radius in self.spec.obstacles:
            mask = ellipse_mask(radius * self.sx, radius * self.sy)
            peg = Sprite(mask, PEG, bg.shape[1])
            peg.draw(flat, *self._corner(x_frac * world_width, y_frac * self.world_height, mask.shape))
        return bg

    def _corner(self, x: float, y: float, shape: tuple[int, int]) -> tuple[int, int]:
        """Frame (row, col) of the top-left corner of a sprite centred at world (x, y)."""
        row = int((self.world_height - y) * self.sy) - shape[0] // 2
        col = int(x * self.sx) - shape[1] // 2
        return min(max(row, 0), self.h - shape[0]), min(max(col, 0), self.w - shape[1])

    def draw(self, basket_x: float, orbs: list[tuple],
             goal: int | None, flip: int = 0) -> np.ndarray:
        """Draw the current state; returns a view of the internal frame (copy it to keep it).

        ``flip=1`` draws every orb in the other colour (the ``"orbs"`` cue mode's recolouring).
        """
        np.copyto(self.frame, self.backgrounds[goal])
        b = self.basket
        col = int((basket_x - self.spec.basket_width / 2) * self.sx)
        b.draw(self.flat, self.basket_row, min(max(col, 0), self.w - b.w))
        for x, y, colour, _ in orbs:
            sprite = self.orbs[colour ^ flip]
            sprite.draw(self.flat, *self._corner(x, y, (sprite.h, sprite.w)))
        return self.frame
