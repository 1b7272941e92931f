"""The ``render_mode="human"`` window (pygame, an optional extra: ``pip install orbcatch[human]``)."""

from __future__ import annotations

from typing import Any

import numpy as np


def _pygame():
    try:
        import pygame
    except ImportError as err:  # one clear line instead of a traceback deep in render()
        raise ImportError("render_mode='human' needs pygame: pip install 'orbcatch[human]'") from err
    return pygame


def show_frame(window: Any, frame: np.ndarray, fps: int) -> Any:
    """Blit ``frame`` (H, W, 3) into the window (created on first use); returns the window."""
    pygame = _pygame()
    if window is None:
        pygame.display.init()  # not pygame.init(): no audio device needed
        pygame.display.set_caption("OrbCatch")
        window = {"screen": pygame.display.set_mode((frame.shape[1], frame.shape[0])),
                  "clock": pygame.time.Clock()}
    pygame.event.pump()
    surface = pygame.surfarray.make_surface(np.transpose(frame, (1, 0, 2)))
    window["screen"].blit(surface, (0, 0))
    pygame.display.flip()
    window["clock"].tick(fps)
    return window


def close_window(window: Any) -> None:
    pygame = _pygame()
    pygame.display.quit()
    pygame.quit()
