"""The true and the learned reward side by side on the grid, each with its optimal policy's arrows."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from orbcatch.tabular.display import agg_pyplot
from orbcatch.tabular.gridworlds import GridLayout

if TYPE_CHECKING:  # matplotlib is imported where a figure is drawn: train.py starts 1 s sooner
    from matplotlib.figure import Figure


def _panel(ax, fig, reward: np.ndarray, policy: np.ndarray, layout: GridLayout, terminal: np.ndarray,
           title: str) -> None:
    rows, cols = layout.shape
    grid = np.full((rows, cols), np.nan)
    inside = layout.cell_state >= 0
    grid[inside] = reward[layout.cell_state[inside]]
    image = ax.imshow(grid, cmap="coolwarm", interpolation="nearest")
    fig.colorbar(image, ax=ax, fraction=0.046, pad=0.04)
    if rows * cols <= 150:
        for (r, c), s in np.ndenumerate(layout.cell_state):
            label = layout.labels.get((r, c))
            if s < 0:
                ax.text(c, r, label or "", ha="center", va="center", color="grey")
                continue
            arrow = "" if terminal[s] else layout.arrows[int(policy[s])]
            ax.text(c, r, f"{label + ' ' if label else ''}{reward[s]:.2f}\n{arrow}", ha="center", va="center",
                    fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)


def reward_figure(true_reward: np.ndarray, expert: np.ndarray, learned_reward: np.ndarray, learned: np.ndarray,
                  layout: GridLayout, terminal: np.ndarray, title: str) -> Figure:
    """Left: the world's reward r(s) and the expert's policy; right: the learned R(s) and its optimal policy."""
    rows, cols = layout.shape
    plt = agg_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(min(14.0, max(8.0, 1.6 * cols)), min(8.0, max(3.0, 0.9 * rows))))
    _panel(axes[0], fig, true_reward, expert, layout, terminal, "true reward, expert's policy")
    _panel(axes[1], fig, learned_reward, learned, layout, terminal, "learned reward, its optimal policy")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
