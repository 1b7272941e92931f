"""The MDP class, its validation, Gymnasium import, sparse form, and agreement of all DP solvers."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from orbcatch.tabular.async_dp import async_value_iteration
from orbcatch.tabular.dp import policy_evaluation, policy_iteration, value_iteration
from orbcatch.tabular.dp_vectorised import (
    policy_evaluation_exact,
    policy_evaluation_vectorised,
    policy_iteration_vectorised,
    value_iteration_vectorised,
)
from orbcatch.tabular.env import MDPEnv
from orbcatch.tabular.gridworlds import gridworld_4x3, q_learning_gridworld
from orbcatch.tabular.large import large_gridworld
from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.sparse import to_sparse


def random_mdp(seed: int, S: int, A: int, gamma: float, n_terminal: int = 0) -> MDP:
    rng = np.random.default_rng(seed)
    P = rng.dirichlet(np.ones(S) * 0.5, size=(S, A))
    P[rng.random((S, A, S)) < 0.3] = 0.0  # some impossible successors
    P[..., 0] += 1e-3
    P /= P.sum(-1, keepdims=True)
    R = rng.normal(size=(S, A, S))
    terminal = np.zeros(S, bool)
    terminal[S - n_terminal:] = True
    for s in np.flatnonzero(terminal):
        P[s], R[s] = 0.0, 0.0
        P[s, :, s] = 1.0
    return MDP(P, R, gamma, terminal)


def test_rows_that_do_not_sum_to_one_are_named():
    P = np.zeros((2, 2, 2))
    P[:, :, 0] = 1.0
    P[1, 1] = [0.5, 0.3]
    with pytest.raises(ValueError, match=r"P\[s=1, a=1, :\] sums to 0.8"):
        MDP(P, 0.0, 0.9)
    P[1, 1] = [1.2, -0.2]
    with pytest.raises(ValueError, match=r"P\[s=1, a=1, s'=0\] = 1.2.*\[0, 1\]"):
        MDP(P, 0.0, 0.9)


def test_gamma_and_terminal_states_are_checked():
    P = np.zeros((2, 1, 2))
    P[:, 0, 0] = 1.0
    with pytest.raises(ValueError, match="gamma = 1.5"):
        MDP(P, 0.0, 1.5)
    with pytest.raises(ValueError, match="terminal state 1 must be absorbing"):
        MDP(P, 0.0, 0.9, terminal=[False, True])


@pytest.mark.parametrize("slip", [-0.1, 1.5])
def test_slip_out_of_range(slip):
    with pytest.raises(ValueError, match=r"slip = .*\[0, 1\]"):
        gridworld_4x3(slip=slip)


def test_from_gymnasium_frozen_lake_value_is_the_success_probability():
    """With gamma = 1 and reward 1 only at the goal, V*(start) is the best probability of reaching
    the goal; the greedy policy run in Gymnasium's own env (1000-step limit) succeeds that often."""
    env = gym.make("FrozenLake-v1", max_episode_steps=1000)
    mdp = MDP.from_gymnasium(env, gamma=1.0)
    assert mdp.n_states == 17 and mdp.terminal.sum() == 6  # 4 holes, goal, the added end state
    result = value_iteration_vectorised(mdp, 1e-10)
    assert result.values[0] == pytest.approx(0.8235, abs=1e-3)
    wins = 0
    env.reset(seed=0)
    for _ in range(1000):
        s, _ = env.reset()
        done = False
        while not done:
            s, r, terminated, truncated, _ = env.step(int(result.policy[s]))
            done = terminated or truncated
        wins += r
    assert wins / 1000 == pytest.approx(result.values[0], abs=0.04)


def test_from_gymnasium_taxi_and_cliff_walking():
    taxi = MDP.from_gymnasium(gym.make("Taxi-v4"), gamma=0.99)
    assert (taxi.n_states, taxi.n_actions) == (501, 6)
    u = gym.make("Taxi-v4").unwrapped
    for s, a in [(0, 0), (328, 5), (479, 5)]:  # r(s, a) equals the env's expected reward
        assert taxi.expected_reward[s, a] == pytest.approx(sum(p * r for p, _, r, _ in u.P[s][a]))
    cliff = MDP.from_gymnasium(gym.make("CliffWalking-v1"), gamma=1.0)
    values = value_iteration_vectorised(cliff, 1e-10).values
    assert values[36] == pytest.approx(-13)  # 13 steps along the edge
    assert cliff.terminal[47] and values[47] == 0


def test_sparse_form_and_env_sampling_match_the_dense_mdp():
    mdp, layout = gridworld_4x3(slip=0.2)
    sparse = to_sparse(mdp)
    V = np.linspace(-1, 1, mdp.n_states)
    np.testing.assert_allclose(sparse.q_values(V), mdp.q_values(V), atol=1e-12)
    env = MDPEnv(mdp)
    env.reset(seed=0)
    start, above, right = layout.cell_state[2, 0], layout.cell_state[1, 0], layout.cell_state[2, 1]
    counts = np.zeros(mdp.n_states)
    for _ in range(4000):
        env.state = start
        counts[env.step(0)[0]] += 1
    np.testing.assert_allclose(counts[[above, right, start]] / 4000, [0.8, 0.1, 0.1], atol=0.02)


@pytest.mark.parametrize("slip", [0.0, 0.2])
def test_large_gridworld_equals_the_dense_gridworld(slip):
    """The generator (successor lists) and the dense builder make the same world: same V*."""
    sparse, _ = large_gridworld(6, 7, slip=slip, gamma=0.9)
    dense_P = np.zeros((42, 4, 42))
    dense_R = np.zeros((42, 4, 42))
    prob = np.broadcast_to(sparse.prob, sparse.next_state.shape)
    for (s, a, k), s2 in np.ndenumerate(sparse.next_state):
        dense_P[s, a, s2] += prob[s, a, k]
        dense_R[s, a, s2] = sparse.reward[s, a, k]
    dense = MDP(dense_P, dense_R, 0.9, sparse.terminal)
    np.testing.assert_allclose(value_iteration_vectorised(sparse, 1e-10).values,
                               value_iteration(dense, 1e-12).values, atol=1e-8)
    if slip == 0.0:
        q_grid, _ = q_learning_gridworld(6, 7, gamma=0.9)
        np.testing.assert_allclose(value_iteration_vectorised(sparse, 1e-10).values,
                                   value_iteration_vectorised(q_grid, 1e-10).values, atol=1e-8)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), S=st.integers(2, 7), A=st.integers(1, 4),
       gamma=st.floats(0.0, 0.95), n_terminal=st.integers(0, 1))
def test_value_iteration_policy_iteration_and_exact_solve_agree(seed, S, A, gamma, n_terminal):
    """Property: on random MDPs all solvers find the same V*, and V* is the exact value of the
    policy iteration's policy."""
    mdp = random_mdp(seed, S, A, gamma, n_terminal)
    theta = 1e-11
    reference = policy_iteration_vectorised(mdp)
    tol = 1e-7
    for values in (value_iteration(mdp, theta).values, value_iteration_vectorised(mdp, theta).values,
                   policy_iteration(mdp, theta).values, policy_iteration_vectorised(mdp, exact=False, theta=theta).values,
                   async_value_iteration(mdp, theta, order="random").values,
                   async_value_iteration(mdp, theta, order="prioritized").values):
        np.testing.assert_allclose(values, reference.values, atol=tol)
    np.testing.assert_allclose(policy_evaluation_exact(mdp, reference.policy), reference.values, atol=1e-9)
    pi = np.random.default_rng(seed).dirichlet(np.ones(A), size=S)
    exact = policy_evaluation_exact(mdp, pi)
    np.testing.assert_allclose(policy_evaluation(mdp, pi, theta).values, exact, atol=tol)
    np.testing.assert_allclose(policy_evaluation_vectorised(mdp, pi, theta).values, exact, atol=tol)


def test_prioritized_sweeping_needs_fewer_backups_than_sweeps():
    """On the 10 x 10 Q-learning gridworld the goal's value spreads from one corner: backing up the
    state with the largest Bellman error first needs far fewer single-state backups than sweeps."""
    mdp, _ = q_learning_gridworld(10, 10, gamma=0.9)
    full = value_iteration(mdp, 1e-8)
    prioritized = async_value_iteration(mdp, 1e-8, order="prioritized")
    np.testing.assert_allclose(prioritized.values, full.values, atol=1e-7)
    assert prioritized.backups < full.backups / 3
