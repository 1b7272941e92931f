"""Lecture 000's path planning of a 2-joint arm with policy iteration."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from orbcatch.tabular.arm import Arm, arm_mdp, follow
from orbcatch.tabular.dp_vectorised import policy_iteration_vectorised, value_iteration_vectorised
from orbcatch.tabular.runner import run_tabular


def shortest_moves(mdp, start: int, goal: int) -> int:
    """Breadth-first search over the configuration graph: the fewest moves from start to goal."""
    seen, queue = {start: 0}, deque([start])
    while queue:
        s = queue.popleft()
        for s_next in mdp.next_state[s, :, 0]:
            if int(s_next) not in seen:
                seen[int(s_next)] = seen[s] + 1
                queue.append(int(s_next))
    return seen[goal]


def test_policy_iteration_finds_a_shortest_collision_free_motion():
    """Every move costs Reward_not_in_goal = -1, so the policy's path must be a shortest path in
    the configuration space (36 moves here), avoid every K-obstacle, and move each joint by at
    most one step (Dis) at a time."""
    arm = Arm()
    mdp, _ = arm_mdp(arm, (1, 18), (34, 18), gamma=0.95)
    result = policy_iteration_vectorised(mdp, exact=False, theta=1e-8)
    path = follow(mdp, result.policy, mdp.info["start"])
    assert path[-1] == mdp.info["goal"]
    assert len(path) - 1 == shortest_moves(mdp, mdp.info["start"], mdp.info["goal"]) == 36
    blocked = mdp.info["blocked"].ravel()
    assert not blocked[path].any()
    steps = np.array([divmod(s, arm.n) for s in path])
    d1 = np.abs(np.diff(steps[:, 0]))
    d2 = np.abs((np.diff(steps[:, 1]) + arm.n // 2) % arm.n - arm.n // 2)
    assert d1.max() <= 1 and d2.max() <= 1
    np.testing.assert_allclose(result.values, value_iteration_vectorised(mdp, 1e-10).values, atol=1e-5)
    assert blocked.sum() > 100  # the obstacles really block part of the configuration space


def test_arm_world_through_the_front_door_renders_the_motion(tmp_path):
    cfg = OmegaConf.create({"seed": 0, "eval": {"episodes": 1},
                            "agent": {"family": "tabular", "name": "policy_iteration", "gamma": 0.95, "exact": False},
                            "env": OmegaConf.load(Path(__file__).resolve().parents[1] / "conf" / "env" / "arm_2joint.yaml")})
    result = run_tabular(cfg, tmp_path)
    assert result["return_mean"] == -35.0  # 36 moves: -1 each, 0 for the one into the goal
    assert (tmp_path / "motion.png").stat().st_size > 5000
