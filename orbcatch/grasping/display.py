"""Pictures of the grasp world: the closing of grasps as GIF frames, and the comparison figures."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from orbcatch.grasping.env import GraspEnv


def closing_frames(env: GraspEnv, poses: Sequence[Sequence[int]], every: int = 8, hold: int = 4) -> list[np.ndarray]:
    """Frames of the hand closing at each pose (indices ``(ix, iy, i_theta, i_spread)``), the object
    moving as the physics moves it; the last frame of each grasp is held ``hold`` times."""
    frames: list[np.ndarray] = []
    saved = env.pose.copy()
    for pose in poses:
        env.pose[:] = pose
        result = env.execute(record_every=every)
        env.trials -= 1  # a picture, not a trial
        snaps = result.frames or [None]
        for snap in snaps:
            frames.append(env.render_frame() if snap is None else env.render_frame(snap[1], snap[0]))
        frames.extend([frames[-1]] * hold)
    env.pose[:] = saved
    return frames


def line_figure(panels: list[dict], title: str = "", width: float = 4.2):
    """One row of line plots; each panel ``{"title", "xlabel", "ylabel", "lines": {label: (x, y)}}``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(panels), figsize=(width * len(panels), 3.4), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for label, (x, y) in panel["lines"].items():
            ax.plot(x, y, label=label)
        ax.set_title(panel.get("title", ""), fontsize=10)
        ax.set_xlabel(panel.get("xlabel", ""))
        ax.set_ylabel(panel.get("ylabel", ""))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def bar_figure(groups: dict[str, dict[str, float]], title: str = ""):
    """Grouped bars: ``{metric: {variant: value}}``, one panel per metric."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(groups), figsize=(3.2 * len(groups), 3.2), squeeze=False)
    for ax, (metric, values) in zip(axes[0], groups.items()):
        ax.bar(list(values), list(values.values()), color=["tab:blue", "tab:orange", "tab:green", "tab:red"][:len(values)])
        ax.set_title(metric, fontsize=10)
        ax.tick_params(axis="x", labelsize=8)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig
