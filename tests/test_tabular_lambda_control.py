"""Sarsa(lambda) and Watkins' Q(lambda): the traces by hand on a chain, and learning on the 4x3 world."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from orbcatch.tabular.control_lambda import sarsa_lambda, watkins_q_lambda
from orbcatch.tabular.exploration import LearningRate
from orbcatch.training import train


class Chain(gym.Env):
    """s0 -> s1 -> s2 (terminal), reward 1 on the last step; action 1 does the same as action 0."""

    observation_space, action_space = spaces.Discrete(3), spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.s = 0
        return 0, {}

    def step(self, a):
        self.s += 1
        return self.s, float(self.s == 2), self.s == 2, False, {}


def scripted(actions):
    it = iter(actions)
    return lambda q, rng: next(it)


def run(fn, actions, lam, trace="replacing"):
    return fn(Chain(), episodes=1, gamma=1.0, alpha=LearningRate(0.5), explorer=scripted(actions),
              rng=np.random.default_rng(0), lambda_=lam, trace=trace).q


def test_sarsa_lambda_by_hand_on_the_chain():
    # step 1: delta = 0 + Q(s1,0) - Q(s0,0) = 0; e(s0,0) = 1 -> 0.5.  step 2: delta = 1 - Q(s1,0) = 1,
    # e(s1,0) = 1: Q(s1,0) += 0.5 * 1 * 1 = 0.5 and Q(s0,0) += 0.5 * 1 * 0.5 = 0.25
    q = run(sarsa_lambda, [0, 0, 0], lam=0.5)
    assert q[0, 0] == pytest.approx(0.25) and q[1, 0] == pytest.approx(0.5) and q[:, 1].tolist() == [0, 0, 0]
    assert run(sarsa_lambda, [0, 0, 0], lam=0.0)[0, 0] == 0.0  # lambda 0: one-step Sarsa, no credit to s0
    assert run(sarsa_lambda, [0, 0, 0], lam=1.0)[0, 0] == pytest.approx(0.5)


def test_watkins_cuts_the_traces_after_an_exploratory_action_and_sarsa_does_not():
    def two_episodes(fn):  # episode 1 makes action 0 greedy in s1 (Q = 0.5); episode 2 explores there
        env, q = Chain(), None
        explorer = scripted([0, 0, 0, 0, 1, 0])
        result = fn(env, episodes=2, gamma=1.0, alpha=LearningRate(0.5), explorer=explorer,
                    rng=np.random.default_rng(0), lambda_=1.0)
        q = result.q
        return q
    w, s = two_episodes(watkins_q_lambda), two_episodes(sarsa_lambda)
    # episode 1 (lambda 1): Q(s0,0) = 0.5, Q(s1,0) = 0.5.  Episode 2, step 1 (a' = 1 in s1, exploratory):
    # Watkins: delta = 0 + max Q(s1) - Q(s0,0) = 0, then e <- 0;  step 2 from (s1, 1): delta = 1,
    # only e(s1,1) = 1: Q(s1,1) = 0.5, Q(s0,0) stays 0.5.
    assert w[0, 0] == pytest.approx(0.5) and w[1, 1] == pytest.approx(0.5) and w[1, 0] == pytest.approx(0.5)
    # Sarsa: step 1 delta = Q(s1,1) - Q(s0,0) = -0.5 -> Q(s0,0) = 0.25; step 2 delta = 1, e(s0,0) = 1,
    # e(s1,1) = 1: Q(s1,1) = 0.5, Q(s0,0) = 0.25 + 0.5 = 0.75
    assert s[0, 0] == pytest.approx(0.75) and s[1, 1] == pytest.approx(0.5)


def test_replacing_traces_cap_the_trace_at_one():
    class Loop(Chain):  # s0 -a0-> s0 once, then on: the pair (s0, 0) is visited twice
        def step(self, a):
            self.n = getattr(self, "n", 0) + 1
            if self.n == 1:
                return 0, 0.0, False, False, {}
            return super().step(a)
    for trace, expected in (("accumulating", 0.5 * (1 * 1 + 1)), ("replacing", 0.5)):
        q = sarsa_lambda(Loop(), episodes=1, gamma=1.0, alpha=LearningRate(0.5), explorer=scripted([0] * 4),
                         rng=np.random.default_rng(0), lambda_=1.0, trace=trace).q
        # the last step (delta = 1) credits (s0, 0) with its trace: 2 (accumulating) or 1 (replacing)
        assert q[0, 0] == pytest.approx(expected), trace


@pytest.mark.parametrize("agent", ["sarsa_lambda", "watkins_q_lambda"])
def test_lambda_control_learns_the_4x3_world_through_train_py(tmp_path, compose_cfg, agent):
    common = ["env=gridworld_4x3", "torch_threads=1", "progress=false"]
    train(compose_cfg(["agent=value_iteration", *common], tmp_path / "vi"))
    train(compose_cfg([f"agent={agent}", "agent.episodes=400", "agent.alpha=0.2", "agent.lambda_=0.8", *common],
                      tmp_path / "td"))
    vi, td = (json.loads((tmp_path / name / "eval.json").read_text()) for name in ("vi", "td"))
    path = [(2, 0), (1, 0), (0, 0), (0, 1), (0, 2)]  # the start (bottom left) up and along the top to +1
    assert [td["policy"][r][c] for r, c in path] == [vi["policy"][r][c] for r, c in path] == ["↑", "↑", "→", "→", "→"]
    assert abs(td["values"][2][0] - vi["values"][2][0]) < 0.1  # V(start) near V*(start) = 0.78
