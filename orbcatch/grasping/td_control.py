"""TD(lambda) control on a dynamic Q-table: Sarsa(lambda) and Watkins' Q(lambda), with the AVC.

Lecture 000, "Learning Strategy": "TD(lambda)-algorithm, learning in episodes, episode ends after a
fixed number of steps or after a grasp trial". The backward view with eligibility traces (Sutton &
Barto 1998, 7.5 and 7.6):

    delta   = r + gamma Q(s', a') - Q(s, a)          Sarsa(lambda): a' the action taken next
    delta   = r + gamma max_b Q(s', b) - Q(s, a)     Watkins' Q(lambda)
    e(s, a) = e(s, a) + 1  (accumulating)  or  1  (replacing)
    Q(x, y) = Q(x, y) + alpha delta e(x, y)   and   e(x, y) = gamma lambda e(x, y)   for every traced (x, y)

Watkins' Q(lambda) cuts the traces (``e = 0``) after an exploratory action, since what follows is not
the greedy policy's experience. With ``cutoff_beta`` set, an update of a grasp action follows the
automatic value cutoff (``avc.py``): the entry is updated only if ``0 <= Q(s, a) < r beta`` and
removed otherwise; the same ``delta`` still reaches the other traced pairs (the moves that led there).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.grasping import avc
from orbcatch.grasping.qtable import DynamicQTable, State


def check_lambda(lambda_: float) -> None:
    if not 0.0 <= lambda_ <= 1.0:
        raise ValueError(f"lambda_ = {lambda_!r}: the trace decay needs 0 <= lambda <= 1")


@dataclass
class TDLambdaControl:
    n_actions: int
    alpha: float = 0.5
    gamma: float = 0.9
    lambda_: float = 0.8
    epsilon: float = 0.1
    method: str = "sarsa"                 # "sarsa" | "watkins"
    trace: str = "replacing"              # "replacing" | "accumulating"
    cutoff_beta: float | None = 0.95      # None: no automatic value cutoff
    cutoff_actions: tuple[int, ...] = ()  # the grasp action(s) the cutoff applies to
    table: DynamicQTable = field(init=False)

    def __post_init__(self) -> None:
        check_lambda(self.lambda_)
        if self.cutoff_beta is not None:
            avc.check_beta(self.cutoff_beta)
        if self.method not in ("sarsa", "watkins") or self.trace not in ("replacing", "accumulating"):
            raise ValueError(f"method = {self.method!r}, trace = {self.trace!r}: allowed sarsa|watkins, "
                             "replacing|accumulating")
        self.table = DynamicQTable(self.n_actions)

    def update(self, traces: dict[tuple[State, int], float], s: State, a: int, r: float, delta: float) -> None:
        """Spread ``delta`` over the traces; the cutoff decides on (s, a) itself."""
        q = self.table
        if self.cutoff_beta is not None and a in self.cutoff_actions and not avc.keeps(q.value(s, a), r, self.cutoff_beta):
            q.remove(s, a)
            traces.pop((s, a), None)
        for (x, y), e in traces.items():
            row = q.row(x)
            if y in row:
                row[y] += self.alpha * delta * e

    def episode(self, env: gym.Env, rng: np.random.Generator, seed: int | None = None,
                max_steps: int = 1000) -> dict[str, Any]:
        """One episode of learning; returns its return, length, and the last step's info."""
        obs, _ = env.reset(seed=seed)
        s = tuple(int(v) for v in obs)
        a = self.table.epsilon_greedy(s, self.epsilon, rng)
        traces: dict[tuple[State, int], float] = {}
        ret, length, info = 0.0, 0, {}
        for _ in range(max_steps):
            obs, r, terminated, truncated, info = env.step(a)
            s_next = tuple(int(v) for v in obs)
            a_next = self.table.epsilon_greedy(s_next, self.epsilon, rng)
            if terminated:
                target = r
            elif self.method == "sarsa":
                target = r + self.gamma * self.table.value(s_next, a_next)
            else:
                target = r + self.gamma * self.table.max_value(s_next)
            delta = target - self.table.value(s, a)
            traces[(s, a)] = 1.0 if self.trace == "replacing" else traces.get((s, a), 0.0) + 1.0
            self.update(traces, s, a, r, delta)
            greedy_next = self.table.value(s_next, a_next) == self.table.max_value(s_next)
            for key in traces:
                traces[key] *= self.gamma * self.lambda_
            if self.method == "watkins" and not greedy_next:
                traces.clear()  # an exploratory a': the traces end here
            ret, length = ret + r, length + 1
            if terminated or truncated:
                break
            s, a = s_next, a_next
        return {"return": ret, "length": length, "info": info}
