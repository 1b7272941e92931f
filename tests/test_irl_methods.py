"""Inverse RL: feature expectations and MaxEnt's passes by hand, LP IRL recovering the expert, the projection step."""

from __future__ import annotations

import numpy as np
import pytest

from orbcatch.irl.apprenticeship import project, projection_method
from orbcatch.irl.demonstrations import Demonstrations, record
from orbcatch.irl.features import empirical_feature_expectations, feature_expectations, one_hot_features
from orbcatch.irl.lp_irl import lp_irl
from orbcatch.irl.maxent import backward_pass, feature_counts, forward_pass, maxent_irl
from orbcatch.irl.planning import optimal_policy, start_value, with_state_reward
from orbcatch.tabular.dp_vectorised import policy_evaluation_exact
from orbcatch.tabular.gridworlds import gridworld_4x3, q_learning_gridworld
from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.worlds import WORLDS


def chain() -> MDP:
    """0 -> 1 -> 2 (terminal), one action, gamma 0.9, start in 0."""
    P = np.zeros((3, 1, 3))
    P[0, 0, 1] = P[1, 0, 2] = P[2, 0, 2] = 1.0
    return MDP(P, 0.0, 0.9, terminal=[False, False, True], start=[1.0, 0.0, 0.0])


def chain_demos(*paths: list[int]) -> Demonstrations:
    return Demonstrations("chain", 3, 1, [(np.array(p), np.zeros(len(p) - 1, np.int64)) for p in paths])


def test_feature_expectations_by_hand_on_a_3_state_chain():
    mdp = chain()
    phi = one_hot_features(3, mdp.terminal)  # the terminal state's features are 0
    # demo 1: s = 0, 1, 2 -> phi(0) + 0.9 phi(1) + 0.81 * 0 = [1, 0.9, 0]; demo 2: s = 1, 2 -> [0, 1, 0]
    assert empirical_feature_expectations(chain_demos([0, 1, 2], [1, 2]), phi, 0.9) == pytest.approx([0.5, 0.95, 0.0])
    assert feature_expectations(mdp.P, np.zeros(3, np.int64), mdp.start, phi, 0.9) == pytest.approx([1.0, 0.9, 0.0])
    phi2 = np.array([[1.0, 0.0], [1.0, 1.0], [0.0, 0.0]])  # phi(s) = [1, s] off the terminal
    assert empirical_feature_expectations(chain_demos([0, 1, 2]), phi2, 0.9) == pytest.approx([1.9, 0.9])
    assert feature_counts(chain_demos([0, 1, 2], [1, 2]), phi, horizon=3) == pytest.approx([0.5, 1.0, 0.0])


def test_maxent_backward_and_forward_pass_by_hand():
    """0 -a0-> 1 (r = 1), 0 -a1-> 2 (r = 0), then both -> 3 (terminal); T = 3 states.
    t = 2: Z_1 = e, Z_2 = 1 (the terminal: 1); t = 1: Z_{a, 1} = e * 1 for both actions, Z_1 = 2e, Z_2 = 2;
    t = 0: Z_{a0} = e^0 * 2e, Z_{a1} = 2, so pi_0(a0 | 0) = e / (e + 1)."""
    P = np.zeros((4, 2, 4))
    P[0, 0, 1] = P[0, 1, 2] = 1.0
    P[1, :, 3] = P[2, :, 3] = P[3, :, 3] = 1.0
    mdp = MDP(P, 0.0, 0.9, terminal=[False, False, False, True], start=[1.0, 0, 0, 0])
    reward = np.array([0.0, 1.0, 0.0, 0.0])
    policies = backward_pass(mdp, reward, horizon=3)
    p = np.e / (np.e + 1)
    assert policies[0, 0] == pytest.approx([p, 1 - p])
    assert policies[1, 1] == pytest.approx([0.5, 0.5])
    assert forward_pass(mdp, policies, mdp.start) == pytest.approx([1.0, p, 1 - p, 1.0])


@pytest.mark.parametrize("world", ["4x3", "qlearning_3x3", "qlearning_4x4"])
def test_lp_irl_recovers_a_reward_whose_optimal_policy_is_the_experts(world):
    mdp = {"4x3": lambda: gridworld_4x3(0.2, -0.02, 0.99)[0], "qlearning_3x3": lambda: q_learning_gridworld(3, 3, 0.9)[0],
           "qlearning_4x4": lambda: q_learning_gridworld(4, 4, 0.9)[0]}[world]()
    expert = optimal_policy(mdp)
    result = lp_irl(mdp.P, expert, mdp.gamma, penalty=1.05, r_max=1.0, margin=0.01, terminal=mdp.terminal)
    assert np.abs(result.reward).max() <= 1.0 + 1e-9 and np.all(result.reward[mdp.terminal] == 0)
    learned = optimal_policy(mdp, result.reward)
    live = ~mdp.terminal
    assert (learned[live] == expert[live]).all()
    assert start_value(mdp, learned) == pytest.approx(start_value(mdp, expert))
    # Theorem 3's condition, read off Q of the learned reward: Q(s, a1) - Q(s, a) = gamma (P_a1 - P_a) V >= gamma margin
    shaped = with_state_reward(mdp, result.reward)
    Q = shaped.q_values(policy_evaluation_exact(shaped, expert))
    for s in np.flatnonzero(live):
        for a in range(mdp.n_actions):
            if np.abs(mdp.P[s, a] - mdp.P[s, expert[s]]).max() > 1e-12:
                assert Q[s, expert[s]] - Q[s, a] >= mdp.gamma * 0.01 - 1e-9


def test_projection_step_by_hand_and_the_method_matches_the_expert():
    assert project(np.array([0.0, 0.0]), np.array([2.0, 0.0]), np.array([1.0, 1.0])) == pytest.approx([1.0, 0.0])
    mdp = gridworld_4x3(0.2, -0.02, 0.99)[0]
    phi = one_hot_features(mdp.n_states, mdp.terminal)
    expert = optimal_policy(mdp)
    mu_expert = feature_expectations(mdp.P, expert, mdp.start, phi, mdp.gamma)  # exact: infinitely many demos
    result = projection_method(mdp, phi, mu_expert, epsilon=1e-3, max_iterations=100)
    assert min(result.distances) < 1e-6  # the expert's own policy was found
    assert start_value(mdp, optimal_policy(mdp, result.reward)) == pytest.approx(start_value(mdp, expert), abs=1e-6)
    assert result.margins[1] < result.margins[0]  # t_i falls


def test_maxent_learns_the_deterministic_gridworld_from_20_demonstrations():
    world = WORLDS["gridworld_qlearning"](0.9)
    mdp = world.mdp
    expert = optimal_policy(mdp)
    demos = record(world.make_env(False), expert, 20, 0, "gridworld_qlearning", 200)
    result = maxent_irl(mdp, one_hot_features(mdp.n_states, mdp.terminal), demos, lr=0.1, iterations=100, horizon=20)
    assert result.gradient_norms[-1] < 0.1 * result.gradient_norms[0]
    assert start_value(mdp, optimal_policy(mdp, result.reward)) / start_value(mdp, expert) > 0.95
