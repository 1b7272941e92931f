"""Lecture 000's two reward functions for faster learning: backstep punishment and reward distance reduction.

* Backstep punishment: "in case the agent chooses a backstep, the agent may carry out this step
  but an artificial, negative reinforcement-signal is generated":
  ``r_BP = 100 if transition to goal state, -1 if backstep, 0 else``. A backstep is a move back to
  the state of the step before, so the signal depends on the last two states: a wrapper.
* Reward distance reduction: ``r_RDR = 100 if s' = s_g, 50 if |s' - s_g| < |s - s_g|, 0 else``
  with the states as coordinate vectors. It depends on (s, s') only, so it is a new MDP.

Caution (found by the tests, not on the slide): with gamma = 0.9 the RDR bonus makes circling
pay more than arriving. Stepping closer (+50) and back (0) forever is worth 50 / (1 - 0.81) = 263,
reaching G from next door only 100, so the optimal policy of the RDR world never reaches the goal.
Shaping that keeps the optimal policy must be potential-based, ``F = gamma Phi(s') - Phi(s)``
(Ng, Harada & Russell 1999).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.tabular.mdp import MDP


class BackstepPunishment(gym.Wrapper):
    """Adds ``penalty`` (-1 on the slide) when s' equals the state before s (a step straight back).

    On the Q-learning gridworld (100 on entering G, else 0) the reward becomes exactly ``r_BP``.
    """

    def __init__(self, env: gym.Env, penalty: float = -1.0) -> None:
        super().__init__(env)
        self.penalty = penalty
        self._previous: int | None = None
        self._current: int | None = None

    def reset(self, **kwargs: Any) -> tuple[Any, dict]:
        obs, info = self.env.reset(**kwargs)
        self._previous, self._current = None, int(obs)
        return obs, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        backstep = self._previous is not None and int(obs) == self._previous and int(obs) != self._current
        if backstep:
            reward += self.penalty
        info["backstep"] = backstep
        self._previous, self._current = self._current, int(obs)
        return obs, reward, terminated, truncated, info


def reward_distance_reduction(mdp: MDP, coords: np.ndarray, goal: int, *, goal_reward: float = 100.0,
                              bonus: float = 50.0) -> MDP:
    """The MDP with ``R[s, a, s'] = r_RDR(s, s')`` of the slide (coords: (S, 2) state vectors)."""
    distance = np.linalg.norm(coords - coords[goal], axis=1)  # |s - s_g|, (S,)
    closer = distance[None, :] < distance[:, None]  # (S, S'): |s' - s_g| < |s - s_g|
    R = np.where(closer, bonus, 0.0)[:, None, :].repeat(mdp.n_actions, axis=1)
    R[:, :, goal] = goal_reward
    R[mdp.terminal] = 0.0
    shaped = MDP(mdp.P, R, mdp.gamma, mdp.terminal, mdp.start, name=f"{mdp.name}+rdr", info=dict(mdp.info))
    return shaped
