"""Any explicit MDP as a Gymnasium environment, so the model-free learners meet it only by sampling.

The learners of ``prediction.py``, ``control.py`` and ``replay.py`` take any environment with
``Discrete`` observations and actions: this one, or Gymnasium's own FrozenLake, Taxi, CliffWalking.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.sparse import SparseMDP, to_sparse


class MDPEnv(gym.Env):
    """Samples ``s' ~ P[s, a, :]`` and pays ``R[s, a, s']``; an episode ends in a terminal state.

    | | |
    |---|---|
    | Observation | ``Discrete(S)``: the state index |
    | Action | ``Discrete(A)`` |
    | Reward | ``R[s, a, s']`` of the MDP |
    | Start | ``s_0 ~ mdp.start`` |
    | Termination | entering a state with ``mdp.terminal[s']`` |
    | Truncation | by a ``TimeLimit`` wrapper, if any (see ``make_env``) |
    """

    metadata = {"render_modes": []}

    def __init__(self, mdp: MDP | SparseMDP) -> None:
        self.mdp = mdp
        sparse = to_sparse(mdp) if isinstance(mdp, MDP) else mdp
        S, A, K = sparse.next_state.shape
        self._next = sparse.next_state
        self._cumprob = np.cumsum(np.broadcast_to(sparse.prob, (S, A, K)), axis=-1)
        self._reward = np.broadcast_to(sparse.reward, (S, A, K))
        self._start_cdf = np.cumsum(mdp.start)
        self.observation_space = gym.spaces.Discrete(S)
        self.action_space = gym.spaces.Discrete(A)
        self.state = 0

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[int, dict]:
        super().reset(seed=seed)
        self.state = int(np.searchsorted(self._start_cdf, self.np_random.random() * self._start_cdf[-1], "right"))
        return self.state, {}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict]:
        s, a = self.state, int(action)
        k = int(np.searchsorted(self._cumprob[s, a], self.np_random.random() * self._cumprob[s, a, -1], "right"))
        k = min(k, self._next.shape[-1] - 1)
        self.state = int(self._next[s, a, k])
        return self.state, float(self._reward[s, a, k]), bool(self.mdp.terminal[self.state]), False, {}


def make_env(mdp: MDP | SparseMDP, max_steps: int | None = None) -> gym.Env:
    """``MDPEnv(mdp)`` with a ``TimeLimit`` of ``max_steps`` when given."""
    env: gym.Env = MDPEnv(mdp)
    if max_steps:
        env = gym.wrappers.TimeLimit(env, max_episode_steps=int(max_steps))
    return env
