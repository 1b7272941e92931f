"""A toy agent registered from outside the package (``agent.family=tests.plugins.toy_agent.SPEC``):
a greedy bandit over actions, learning the mean reward of each from the episodes it plays.
It exists to show that adding an agent is one file and its spec (tests/test_registry.py)."""

from __future__ import annotations

from typing import Any

import numpy as np

from orbcatch.experiment.context import RunContext
from orbcatch.experiment.episode_info import as_final_info
from orbcatch.plugins import epsilon_greedy
from orbcatch.registry import AgentSpec


class BanditAgent:
    """Q(a) = mean reward of action a so far; acts epsilon-greedily on it, whatever the state."""

    def __init__(self, n_actions: int, seed: int = 0) -> None:
        self.n_actions, self.rng = n_actions, np.random.default_rng(seed)
        self.total, self.count = np.zeros(n_actions), np.zeros(n_actions)

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        q = self.total / np.maximum(self.count, 1)
        return epsilon_greedy(lambda: np.full(len(obs), int(q.argmax())), len(obs), self.n_actions, epsilon,
                              self.rng if rng is None else rng)

    def update(self, action: int, reward: float) -> None:
        self.total[action] += reward
        self.count[action] += 1

    def state_dict(self) -> dict[str, Any]:
        return {"total": self.total.tolist(), "count": self.count.tolist()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.total, self.count = np.asarray(state["total"]), np.asarray(state["count"])


def train_bandit(ctx: RunContext) -> dict[str, Any]:
    env = ctx.env_factory()
    agent = BanditAgent(int(env.action_space.n), ctx.cfg.seed)
    ctx.log_start(None)
    step, obs = ctx.restore(agent), env.reset(seed=ctx.cfg.seed)[0]
    while step < ctx.cfg.total_steps:
        action = int(agent.act(obs[None], 0.3)[0])
        obs, reward, terminated, truncated, info = env.step(action)
        agent.update(action, float(reward))
        step += 1
        if terminated or truncated:
            ctx.log_episodes(*as_final_info([info]), step)
            obs = env.reset()[0]
        ctx.maybe_evaluate(agent, step)
    env.close()
    return ctx.finish(agent, step, extra={"pulls": agent.count.tolist()})


SPEC = AgentSpec(train=train_bandit, build=lambda cfg, obs_shape, n_actions, device: BanditAgent(n_actions, cfg.seed))
