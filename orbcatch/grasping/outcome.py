"""What an experiment hands the runner: a summary for ``eval.json``, scalars for TensorBoard, a figure, GIF frames."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class Outcome:
    summary: dict[str, Any]                      # eval.json (must hold "return_mean")
    scalars: list[tuple[str, float, int]] = field(default_factory=list)  # (tag, value, step)
    figures: dict[str, Any] = field(default_factory=dict)                # file stem -> matplotlib figure
    frames: list[np.ndarray] = field(default_factory=list)               # grasps.gif

    def log_series(self, tag: str, values: list[float], steps: list[int] | None = None) -> None:
        for i, v in enumerate(values):
            self.scalars.append((tag, float(v), int(steps[i]) if steps is not None else i + 1))
