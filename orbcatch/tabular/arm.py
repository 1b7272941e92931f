"""Path planning of a 2-joint arm with policy iteration (lecture 000, 'Path Planning with Policy Iteration').

* States: the discretised configuration space (theta_1, theta_2), every combination of joint angles
  one state; the goal configuration is terminal.
* Actions A(s): move to a neighbour configuration, one or both joints by +-Dis (8 moves). Moves
  into a K-obstacle (a configuration where a link touches a workspace obstacle) or past the joint
  limits are not in A(s); with a fixed action set they leave the arm where it is, which policy
  iteration never prefers.
* Rewards: ``Reward_not_in_goal`` on every move, ``Reward_in_goal`` on reaching the goal;
  infinite-horizon discounted (gamma < 1), a deterministic policy, evaluation stopped at theta.

Because every move costs the same, the policy's path is a shortest path in configuration space.
:func:`render_motion` draws it as the slide's 'found sequence of motion'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from orbcatch.tabular.gridworlds import GridLayout
from orbcatch.tabular.sparse import SparseMDP

MOVES_8 = [(d1, d2) for d1 in (-1, 0, 1) for d2 in (-1, 0, 1) if (d1, d2) != (0, 0)]
ARROWS_8 = ("↖", "↑", "↗", "←", "→", "↙", "↓", "↘")  # rows: theta_1 index, cols: theta_2 index


@dataclass
class Arm:
    """Two links from the origin; joint 1 in [0, pi], joint 2 in [-pi, pi); circular obstacles."""

    links: tuple[float, float] = (1.0, 0.8)
    obstacles: tuple[tuple[float, float, float], ...] = ((1.0, 1.1, 0.3), (-0.9, 0.9, 0.25))
    n: int = 36  # steps per joint: Dis = range / n

    def angles(self) -> tuple[np.ndarray, np.ndarray]:
        return np.linspace(0, np.pi, self.n), np.linspace(-np.pi, np.pi, self.n, endpoint=False)

    def joints(self, t1: np.ndarray, t2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elbow and hand positions, each (..., 2)."""
        l1, l2 = self.links
        elbow = np.stack([l1 * np.cos(t1), l1 * np.sin(t1)], -1)
        hand = elbow + np.stack([l2 * np.cos(t1 + t2), l2 * np.sin(t1 + t2)], -1)
        return elbow, hand

    def k_obstacles(self) -> np.ndarray:
        """(n, n) bool: configurations where a link touches an obstacle (sampled along the links)."""
        a1, a2 = self.angles()
        t1, t2 = np.meshgrid(a1, a2, indexing="ij")
        elbow, hand = self.joints(t1, t2)
        u = np.linspace(0, 1, 20)[:, None, None, None]
        points = np.concatenate([u * elbow, elbow + u * (hand - elbow)])  # (40, n, n, 2)
        hit = np.zeros(t1.shape, bool)
        for x, y, r in self.obstacles:
            hit |= (np.hypot(points[..., 0] - x, points[..., 1] - y) < r).any(axis=0)
        return hit


def arm_mdp(arm: Arm, start: tuple[int, int], goal: tuple[int, int], gamma: float = 0.95,
            reward_not_in_goal: float = -1.0, reward_in_goal: float = 0.0) -> tuple[SparseMDP, GridLayout]:
    """The configuration-space MDP; states are ``i1 * n + i2`` for joint indices (i1, i2)."""
    n = arm.n
    blocked = arm.k_obstacles()
    for name, cfg in (("start", start), ("goal", goal)):
        if blocked[cfg]:
            raise ValueError(f"{name} configuration {cfg} is inside a K-obstacle")
    i1, i2 = np.divmod(np.arange(n * n), n)
    next_state = np.empty((n * n, len(MOVES_8), 1), dtype=np.int32)
    for a, (d1, d2) in enumerate(MOVES_8):
        j1, j2 = i1 + d1, (i2 + d2) % n  # joint 2 turns all the way round; joint 1 has limits
        ok = (j1 >= 0) & (j1 < n)
        j1 = np.where(ok, j1, i1)
        ok &= ~blocked[j1, j2]
        next_state[:, a, 0] = np.where(ok, j1 * n + j2, i1 * n + i2)
    g = goal[0] * n + goal[1]
    reward = np.where(next_state == g, reward_in_goal, reward_not_in_goal).astype(np.float32)
    terminal = blocked.ravel().copy()
    terminal[g] = True
    next_state[terminal] = np.flatnonzero(terminal)[:, None, None].astype(np.int32)
    reward[terminal] = 0.0
    start_dist = np.zeros(n * n)
    start_dist[start[0] * n + start[1]] = 1.0
    mdp = SparseMDP(next_state, np.ones((1, len(MOVES_8), 1)), reward, gamma, terminal, start_dist, name="arm_2joint")
    mdp.info.update(goal=g, start=start[0] * n + start[1], blocked=blocked)
    cell_state = np.arange(n * n).reshape(n, n)
    cell_state[blocked] = -1
    return mdp, GridLayout(cell_state, ARROWS_8, {goal: "G"})


def follow(mdp: SparseMDP, policy: np.ndarray, start: int, max_steps: int = 10_000) -> list[int]:
    """The states visited from ``start`` under a deterministic policy, until a terminal state."""
    path = [start]
    while not mdp.terminal[path[-1]] and len(path) <= max_steps:
        path.append(int(mdp.next_state[path[-1], policy[path[-1]], 0]))
    return path


def render_motion(arm: Arm, path: list[int], filename: str, frames: int = 12) -> None:
    """The found sequence of motion: the arm at ``frames`` evenly spaced steps of the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a1, a2 = arm.angles()
    picks = np.unique(np.linspace(0, len(path) - 1, min(frames, len(path))).round().astype(int))
    cols = 4
    rows = int(np.ceil(len(picks) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(2.5 * cols, 2.2 * rows), squeeze=False)
    reach = sum(arm.links) * 1.05
    for ax, k in zip(axes.ravel(), picks, strict=False):
        i1, i2 = divmod(path[k], arm.n)
        elbow, hand = arm.joints(np.array(a1[i1]), np.array(a2[i2]))
        for x, y, r in arm.obstacles:
            ax.add_patch(plt.Circle((x, y), r, color="tab:red", alpha=0.6))
        ax.plot([0, elbow[0], hand[0]], [0, elbow[1], hand[1]], "-o", color="tab:blue", lw=3)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach * 0.3, reach)
        ax.set_aspect("equal")
        ax.set_title(f"step {k}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    for ax in axes.ravel()[len(picks):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(filename, dpi=80)
    plt.close(fig)
