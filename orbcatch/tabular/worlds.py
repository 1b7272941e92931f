"""The tabular worlds that ``conf/env/<name>.yaml`` can name, built from the config's ``name`` and fields.

Each builder returns a :class:`World`: the MDP the planners read, the grid layout for printing, and
a factory of Gymnasium environments the learners and the evaluation sample from. Training may see a
shaped reward; evaluation always gets the world's own reward (DESIGN: compare the game score,
never the shaped return).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.tabular.arm import Arm, arm_mdp, follow, render_motion
from orbcatch.tabular.env import make_env
from orbcatch.tabular.gridworlds import GridLayout, gridworld_4x3, gridworld_4x4, q_learning_gridworld
from orbcatch.tabular.large import large_gridworld
from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.shaping import BackstepPunishment, reward_distance_reduction
from orbcatch.tabular.sparse import SparseMDP


@dataclass
class World:
    name: str
    mdp: MDP | SparseMDP
    layout: GridLayout
    make_env: Callable[[bool], gym.Env]  # make_env(train) -> env; train=True may shape the reward
    after_run: Callable[[np.ndarray, Path], None] | None = None  # e.g. render the arm's motion


def _mdp_world(name: str, mdp: MDP | SparseMDP, layout: GridLayout, max_steps: int,
               train_mdp: MDP | SparseMDP | None = None, backstep: float | None = None) -> World:
    def factory(train: bool) -> gym.Env:
        env = make_env(train_mdp if (train and train_mdp is not None) else mdp, max_steps)
        return BackstepPunishment(env, backstep) if (train and backstep is not None) else env
    return World(name, train_mdp or mdp, layout, factory)


def _gym_world(name: str, env_id: str, gamma: float, max_steps: int, layout: GridLayout, **kwargs: Any) -> World:
    def factory(train: bool) -> gym.Env:
        return gym.make(env_id, max_episode_steps=max_steps, **kwargs)
    return World(name, MDP.from_gymnasium(factory(False), gamma), layout, factory)


def build_gridworld_4x4(gamma: float, step_reward: float = -1.0, max_steps: int = 100) -> World:
    mdp, layout = gridworld_4x4(gamma, step_reward)
    return _mdp_world("gridworld_4x4", mdp, layout, max_steps)


def build_gridworld_4x3(gamma: float, slip: float = 0.2, step_reward: float = -0.02, max_steps: int = 100) -> World:
    mdp, layout = gridworld_4x3(slip, step_reward, gamma)
    return _mdp_world("gridworld_4x3", mdp, layout, max_steps)


def build_gridworld_qlearning(gamma: float, rows: int = 4, cols: int = 4, goal_reward: float = 100.0,
                              start: str = "random", shaping: str = "none", max_steps: int = 200) -> World:
    """``shaping``: 'none', 'backstep' (r_BP, -1 per backstep) or 'distance' (r_RDR) for training."""
    if shaping not in ("none", "backstep", "distance"):
        raise ValueError(f"env.shaping = {shaping!r}: allowed values are 'none', 'backstep', 'distance'")
    mdp, layout = q_learning_gridworld(rows, cols, gamma, goal_reward, start)
    train_mdp = None
    if shaping == "distance":
        train_mdp = reward_distance_reduction(mdp, layout.coords(mdp.n_states), mdp.info["goal"],
                                              goal_reward=goal_reward)
    backstep = -1.0 if shaping == "backstep" else None
    return _mdp_world("gridworld_qlearning", mdp, layout, max_steps, train_mdp, backstep)


def build_gridworld_large(gamma: float, rows: int = 100, cols: int = 100, slip: float = 0.0,
                          step_reward: float = 0.0, goal_reward: float = 100.0,
                          obstacle_fraction: float = 0.0, max_steps: int = 10_000) -> World:
    mdp, layout = large_gridworld(rows, cols, slip=slip, step_reward=step_reward, goal_reward=goal_reward,
                                  gamma=gamma, obstacle_fraction=obstacle_fraction)
    return _mdp_world("gridworld_large", mdp, layout, max_steps)


def build_cliff_walking(gamma: float, is_slippery: bool = False, max_steps: int = 500) -> World:
    """Gymnasium's CliffWalking-v1 (Sutton & Barto Example 6.6); actions 0 UP, 1 RIGHT, 2 DOWN, 3 LEFT."""
    cell_state = np.arange(48).reshape(4, 12)
    labels = {(3, c): "cliff" for c in range(1, 11)} | {(3, 11): "G"}
    layout = GridLayout(cell_state, ("↑", "→", "↓", "←"), labels)
    return _gym_world("cliff_walking", "CliffWalking-v1", gamma, max_steps, layout, is_slippery=is_slippery)


def build_frozen_lake(gamma: float, map_name: str = "4x4", is_slippery: bool = True, max_steps: int = 100) -> World:
    """Gymnasium's FrozenLake-v1; actions 0 LEFT, 1 DOWN, 2 RIGHT, 3 UP."""
    if map_name not in ("4x4", "8x8"):
        raise ValueError(f"env.map_name = {map_name!r}: allowed values are '4x4', '8x8'")
    n = int(map_name[0])
    desc = gym.make("FrozenLake-v1", map_name=map_name).unwrapped.desc.astype(str)
    labels = {(r, c): ch for (r, c), ch in np.ndenumerate(desc) if ch in "HG"}
    layout = GridLayout(np.arange(n * n).reshape(n, n), ("←", "↓", "→", "↑"), labels)
    return _gym_world("frozen_lake", "FrozenLake-v1", gamma, max_steps, layout,
                      map_name=map_name, is_slippery=is_slippery)


def build_taxi(gamma: float, max_steps: int = 200) -> World:
    """Gymnasium's Taxi-v4; laid out as 25 taxi cells (rows) x 20 (passenger, destination) pairs."""
    layout = GridLayout(np.arange(500).reshape(25, 20), ("↓", "↑", "→", "←", "P", "D"))
    return _gym_world("taxi", "Taxi-v4", gamma, max_steps, layout)


def build_explicit(gamma: float, P: Any, R: Any, terminal: Any = None, start: Any = None,
                   max_steps: int = 100) -> World:
    """An MDP written out in the config: ``P`` as S x A x S nested lists, ``R`` as S x A x S or R(s)."""
    P = np.asarray(P, dtype=np.float64)
    R = np.asarray(R, dtype=np.float64)
    if P.ndim != 3:
        raise ValueError(f"env.P must be nested lists of shape S x A x S, got shape {P.shape}")
    if R.ndim == 1:
        mdp = MDP.from_state_rewards(P, R, gamma, terminal=terminal, start=start, name="explicit")
    else:
        mdp = MDP(P, R, gamma, terminal, start, name="explicit")
    return _mdp_world("explicit", mdp, GridLayout(np.arange(mdp.n_states)[None, :]), max_steps)


def build_arm_2joint(gamma: float, n: int = 36, start: Any = (1, 18), goal: Any = (34, 18),
                     max_steps: int = 1000) -> World:
    """Lecture 000's 2-joint arm in its discretised configuration space; writes ``motion.png``."""
    arm = Arm(n=n)
    mdp, layout = arm_mdp(arm, tuple(start), tuple(goal), gamma)

    def after_run(policy: np.ndarray, run_dir: Path) -> None:
        render_motion(arm, follow(mdp, policy, mdp.info["start"], max_steps), str(run_dir / "motion.png"))

    world = _mdp_world("arm_2joint", mdp, layout, max_steps)
    world.after_run = after_run
    return world


WORLDS: dict[str, Callable[..., World]] = {
    "gridworld_4x4": build_gridworld_4x4,
    "gridworld_4x3": build_gridworld_4x3,
    "gridworld_qlearning": build_gridworld_qlearning,
    "gridworld_large": build_gridworld_large,
    "cliff_walking": build_cliff_walking,
    "frozen_lake": build_frozen_lake,
    "taxi": build_taxi,
    "explicit": build_explicit,
    "arm_2joint": build_arm_2joint,
}
