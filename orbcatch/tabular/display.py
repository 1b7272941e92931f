"""Value tables as the slides draw them: the grid, a number per cell, the greedy action as an arrow."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from orbcatch.tabular.gridworlds import GridLayout

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn: train.py starts 1 s sooner
    from matplotlib.figure import Figure


def agg_pyplot():
    """matplotlib's pyplot on the file-only Agg backend, imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

MAX_PRINTED = 12  # rows / columns printed in full; bigger grids print their top-left corner
MAX_ANNOTATED = 150  # grids of at most this many cells get numbers and arrows in the heatmap


def format_table(values: np.ndarray, layout: GridLayout, policy: np.ndarray | None = None,
                 decimals: int = 2, terminal: np.ndarray | None = None) -> str:
    """The value table as text, one line per grid row; e.g. ``  0.78 ↑   0.75 ←   0.71 ←   0.49 ←``."""
    rows, cols = layout.shape
    shown_r, shown_c = min(rows, MAX_PRINTED), min(cols, MAX_PRINTED)
    width = decimals + 5
    lines = []
    for r in range(shown_r):
        cells = []
        for c in range(shown_c):
            s = layout.cell_state[r, c]
            label = layout.labels.get((r, c))
            if s < 0:
                text = (label or "#").center(width + 2)
            elif label is not None:  # terminal or special cells print their label (+1, G, T, H, cliff)
                text = f"{label:>{width}}  "
            else:
                arrow = layout.arrows[int(policy[s])] if policy is not None and not (
                    terminal is not None and terminal[s]) else " "
                text = f"{values[s]:>{width}.{decimals}f} {arrow}"
            cells.append(text)
        lines.append(" ".join(cells))
    if (shown_r, shown_c) != (rows, cols):
        lines.append(f"(top-left {shown_r} x {shown_c} of {rows} x {cols} cells)")
    return "\n".join(lines)


def heatmap_figure(values: np.ndarray, layout: GridLayout, policy: np.ndarray | None = None,
                   title: str = "", terminal: np.ndarray | None = None) -> Figure:
    """V as a heatmap laid out as the grid, with the value and greedy arrow written in each cell."""
    rows, cols = layout.shape
    grid = np.full((rows, cols), np.nan)
    inside = layout.cell_state >= 0
    grid[inside] = values[layout.cell_state[inside]]
    size = min(12.0, max(5.5, 0.9 * cols)), min(12.0, max(3.5, 0.9 * rows))
    plt = agg_pyplot()
    fig, ax = plt.subplots(figsize=size)
    image = ax.imshow(grid, cmap="viridis", interpolation="nearest")
    fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
    if rows * cols <= MAX_ANNOTATED:
        for (r, c), s in np.ndenumerate(layout.cell_state):
            label = layout.labels.get((r, c))
            if s < 0:
                ax.text(c, r, label or "", ha="center", va="center", color="grey")
                continue
            arrow = "" if policy is None or (terminal is not None and terminal[s]) else layout.arrows[int(policy[s])]
            text = label if label is not None else f"{values[s]:.2f}\n{arrow}"
            light = image.norm(values[s]) > 0.6  # dark text on the bright end of viridis
            ax.text(c, r, text, ha="center", va="center", color="black" if light else "white", fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
