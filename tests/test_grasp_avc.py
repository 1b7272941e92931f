"""The automatic value cutoff's rule with hand-computed numbers, and TD(lambda) traces on a chain."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from orbcatch.grasping import avc
from orbcatch.grasping.qtable import DynamicQTable
from orbcatch.grasping.td_control import TDLambdaControl


@pytest.mark.parametrize(("q", "r", "kept"), [
    (0.0, 0.3, True),     # first trial of a stable grasp: 0 <= 0 < 0.285
    (0.0, -1.0, False),   # unstable grasp: 0 < -0.95 fails, removed at once
    (0.0, -100.0, False),  # a miss
    (0.28, 0.3, True),    # 0.28 < 0.285
    (0.29, 0.3, False),   # evaluated sufficiently: 0.29 >= 0.285
    (-0.1, 0.3, False),   # a negative value is removed
])
def test_the_slides_condition(q, r, kept):
    assert avc.keeps(q, r, beta=0.95) is kept


class OneGrasp(gym.Env):
    """One state, one action: the grasp, reward ``r``, terminal."""

    observation_space = gym.spaces.MultiDiscrete([1])
    action_space = gym.spaces.Discrete(1)

    def __init__(self, r: float) -> None:
        self.r = r

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.array([0]), {}

    def step(self, action):
        return np.array([0]), self.r, True, False, {}


def test_a_stable_grasp_is_updated_five_times_then_removed():
    """alpha = 0.5, r = 0.4: Q = 0.2, 0.3, 0.35, 0.375, 0.3875; the 6th trial finds 0.3875 >= 0.38: removed."""
    learner = TDLambdaControl(1, alpha=0.5, epsilon=0.0, cutoff_beta=0.95, cutoff_actions=(0,))
    env, rng, seen = OneGrasp(0.4), np.random.default_rng(0), []
    for _ in range(5):
        learner.episode(env, rng)
        seen.append(learner.table.q[(0,)][0])
    assert seen == pytest.approx([0.2, 0.3, 0.35, 0.375, 0.3875])
    learner.episode(env, rng)
    assert 0 not in learner.table.q[(0,)] and learner.table.removed == 1 and learner.table.size == 0


def test_an_unstable_grasp_is_removed_at_its_first_trial_and_kept_without_cutoff():
    cut = TDLambdaControl(1, alpha=0.5, epsilon=0.0, cutoff_beta=0.95, cutoff_actions=(0,))
    cut.episode(OneGrasp(-1.0), np.random.default_rng(0))
    assert cut.table.size == 0
    plain = TDLambdaControl(1, alpha=0.5, epsilon=0.0, cutoff_beta=None, cutoff_actions=(0,))
    for _ in range(3):
        plain.episode(OneGrasp(-1.0), np.random.default_rng(0))
    assert plain.table.q[(0,)][0] == pytest.approx(-0.875)  # -0.5, -0.75, -0.875


class Chain(gym.Env):
    """States 0..3, one action 'forward'; reaching 3 pays 1 and ends."""

    observation_space = gym.spaces.MultiDiscrete([4])
    action_space = gym.spaces.Discrete(1)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.s = 0
        return np.array([0]), {}

    def step(self, action):
        self.s += 1
        return np.array([self.s]), float(self.s == 3), self.s == 3, False, {}


@pytest.mark.parametrize("method", ["sarsa", "watkins"])
def test_traces_carry_the_final_td_error_back(method):
    """alpha = 1, gamma = 1, lambda = 0.5, replacing traces: one episode gives Q(2) = 1, Q(1) = 0.5, Q(0) = 0.25."""
    learner = TDLambdaControl(1, alpha=1.0, gamma=1.0, lambda_=0.5, epsilon=0.0, method=method, cutoff_beta=None)
    learner.episode(Chain(), np.random.default_rng(0))
    assert [learner.table.value((s,), 0) for s in range(3)] == pytest.approx([0.25, 0.5, 1.0])


def test_the_table_grows_only_with_visited_states():
    q = DynamicQTable(9)
    assert q.size == 0
    q.row((1, 2))
    q.row((1, 2))
    q.remove((1, 2), 8)
    assert (q.n_states, q.size, q.removed) == (1, 8, 1)


@pytest.mark.parametrize(("field", "value"), [("lambda_", 1.2), ("lambda_", -0.1), ("cutoff_beta", 1.5)])
def test_out_of_range_parameters_are_refused(field, value):
    with pytest.raises(ValueError, match=field.rstrip("_").split("_")[-1]):
        TDLambdaControl(1, **{field: value})


class Chain2(Chain):
    action_space = gym.spaces.Discrete(2)  # both actions go forward


@pytest.mark.parametrize(("method", "q0"), [("sarsa", 1.0), ("watkins", 0.1)])
def test_watkins_cuts_the_traces_after_an_exploratory_action(method, q0):
    """Q(s, 0) = 0.1, Q(s, 1) = 0 at the start; the actions taken are 0, 1 (exploratory), 0; alpha = gamma =
    lambda = 1. Sarsa: deltas -0.1, 0.1, 0.9 all reach (s0, 0): 0.1 - 0.1 + 0.1 + 0.9 = 1.0. Watkins: delta 0
    at s0 (target max Q(s1) = 0.1), then the exploratory a' = 1 clears the traces: Q(s0, 0) stays 0.1, and
    (s1, 1), (s2, 0) both end at 1.0."""
    learner = TDLambdaControl(2, alpha=1.0, gamma=1.0, lambda_=1.0, method=method, cutoff_beta=None)
    for s in range(3):
        learner.table.row((s,))[0] = 0.1
    script = iter([0, 1, 0, 0])
    learner.table.epsilon_greedy = lambda s, epsilon, rng: next(script)
    learner.episode(Chain2(), np.random.default_rng(0))
    assert learner.table.value((0,), 0) == pytest.approx(q0)
    assert (learner.table.value((1,), 1), learner.table.value((2,), 0)) == pytest.approx((1.0, 1.0))
