"""Q-learning with experience replay run backwards over the stored learning paths (lecture 000).

An experience is ``e = (s, s', a, r)``; a learning path is the series ``e_1 .. e_L`` of one
episode. After each episode, the ER algorithm of the slide replays the stored paths, each from its
end to its start::

    for k = 1 to N
      for i = L_k down to 1
        update(e_i from series k)

Backwards, the goal's reward runs down the whole path in one pass (100, 90, 81, ... with
gamma = 0.9), where forward Q-learning moves it one step per episode.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from orbcatch.tabular.control import q_learning_update
from orbcatch.tabular.exploration import Explorer, LearningRate
from orbcatch.tabular.learning import LearningResult, first_reset, table_sizes

Experience = tuple[int, int, int, float, bool]  # (s, s', a, r, terminated), the slide's order


def experience_replay(env: gym.Env, *, episodes: int, gamma: float, alpha: LearningRate,
                      explorer: Explorer, rng: np.random.Generator, memory: int | None = None,
                      passes: int = 1, stop_when: Callable[[np.ndarray], bool] | None = None) -> LearningResult:
    """Online Q-learning, plus ``passes`` backward replays of the last ``memory`` paths (all when
    None) after every episode; ``stop_when(Q)`` as in ``control.q_learning``."""
    S, A = table_sizes(env)
    Q = np.zeros((S, A))
    result = LearningResult(Q.max(axis=1), Q)
    paths: list[list[Experience]] = []
    for episode in range(episodes):
        s = first_reset(env, rng, episode)
        path: list[Experience] = []
        done, ret = False, 0.0
        while not done:
            a = explorer(Q[s], rng)
            s_next, r, terminated, truncated, _ = env.step(a)
            q_learning_update(Q, s, a, r, int(s_next), terminated, gamma, alpha(s, a))
            path.append((s, int(s_next), a, float(r), bool(terminated)))
            s, done, ret = int(s_next), terminated or truncated, ret + r
        paths.append(path)
        if memory is not None:
            del paths[:-memory]
        for _ in range(passes):
            for stored in paths:  # for k = 1 to N
                for s_i, s_next_i, a_i, r_i, term_i in reversed(stored):  # for i = L_k down to 1
                    q_learning_update(Q, s_i, a_i, r_i, s_next_i, term_i, gamma, alpha(s_i, a_i))
                    result.updates += 1
        result.updates += len(path)
        result.log_episode(ret, len(path))
        if stop_when is not None and stop_when(Q):
            break
    result.values = Q.max(axis=1)
    return result
