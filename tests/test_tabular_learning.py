"""Model-free learners against the slides, the textbook and hand computations."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from orbcatch.tabular.control import q_learning, q_learning_update, sarsa
from orbcatch.tabular.dp import uniform_random_policy
from orbcatch.tabular.dp_vectorised import policy_evaluation_exact, value_iteration_vectorised
from orbcatch.tabular.env import make_env
from orbcatch.tabular.exploration import LearningRate, boltzmann, epsilon_greedy
from orbcatch.tabular.gridworlds import gridworld_4x3, gridworld_4x4, q_learning_gridworld
from orbcatch.tabular.model_based import certainty_equivalence
from orbcatch.tabular.prediction import first_visit_monte_carlo, td0, td_lambda
from orbcatch.tabular.replay import experience_replay
from orbcatch.tabular.shaping import BackstepPunishment, reward_distance_reduction

NORTH, EAST, SOUTH, WEST = range(4)


def slide_state(mdp, name: str) -> int:
    return next(s for s, n in mdp.info["slide_names"].items() if n == name)


def test_q_learning_update_is_the_slide_rule():
    """Lecture 000: Q(S11, up) = 0 + 0.9 * 100 = 90, Q(S10, right) = 0 + 0.9 * 90 = 81 (alpha = 1);
    lecture 002's (1 - alpha) Q + alpha [r + gamma max Q] for alpha = 0.5."""
    Q = np.zeros((3, 4))
    Q[2] = [0, 100, 0, 0]
    q_learning_update(Q, 1, NORTH, 0.0, 2, False, 0.9, 1.0)
    assert Q[1, NORTH] == 90
    q_learning_update(Q, 0, EAST, 0.0, 1, False, 0.9, 1.0)
    assert Q[0, EAST] == 81
    q_learning_update(Q, 0, EAST, 10.0, 2, True, 0.9, 0.5)  # terminal: no bootstrap
    assert Q[0, EAST] == pytest.approx(0.5 * 81 + 0.5 * 10)


def test_q_learning_gridworld_reaches_the_slide_values():
    """Lecture 000 'Example: GridWorld (3)', gamma 0.9, alpha 1: along the path S1 -> S2 -> S6 -> S10 -> S11
    -> S15 -> G the learned Q-values are 59, 65.6, 72.9, 81, 90, 100.

    The slide prints 60 for Q(S2, up). That is a slide error: Q(S1, right) = 0.9 * max Q(S2, .) = 59
    on the same slide needs max Q(S2, .) = 65.6, and Q(S2, up) = 0.9 * V(S6) = 0.9 * 72.9 = 65.6.
    """
    mdp, _ = q_learning_gridworld(4, 4, gamma=0.9)
    result = q_learning(make_env(mdp, 200), episodes=300, gamma=0.9, alpha=LearningRate(1.0),
                        explorer=epsilon_greedy(0.5), rng=np.random.default_rng(0))
    Q = result.q
    path = [("S1", EAST, 59.049), ("S2", NORTH, 65.61), ("S6", NORTH, 72.9), ("S10", EAST, 81.0),
            ("S11", NORTH, 90.0), ("S15", EAST, 100.0)]
    for name, action, expected in path:
        assert Q[slide_state(mdp, name), action] == pytest.approx(expected, abs=1e-9), name
    q_star = mdp.q_values(value_iteration_vectorised(mdp, 1e-12).values)
    np.testing.assert_allclose(Q[~mdp.terminal], q_star[~mdp.terminal], atol=1e-9)


def test_backward_replay_spreads_the_goal_reward_down_the_whole_path_at_once():
    """Lecture 000 'Experience Replay (4)': 'a learning path can be used in the reverse direction, thus
    the information is spread faster'. After the first episode, replayed backwards, the last
    transition into each state of the path carries gamma^k * 100; plain Q-learning has only the
    final step's 100 (every earlier update saw Q = 0 ahead)."""
    mdp, _ = q_learning_gridworld(4, 4, gamma=0.9, start="corner")
    kwargs = dict(episodes=1, gamma=0.9, alpha=LearningRate(1.0), explorer=epsilon_greedy(1.0))
    plain = q_learning(make_env(mdp, 500), rng=np.random.default_rng(3), **kwargs)
    replayed = experience_replay(make_env(mdp, 500), rng=np.random.default_rng(3), **kwargs)
    assert plain.episode_lengths == replayed.episode_lengths  # the same random learning path
    assert np.count_nonzero(plain.q) == 1 and plain.q.max() == 100
    start = slide_state(mdp, "S1")
    v_star = value_iteration_vectorised(mdp, 1e-12).values
    assert 0 < replayed.values[start] <= v_star[start]
    assert np.count_nonzero(replayed.q) > 1


def test_backward_replay_reaches_optimal_q_in_fewer_episodes():
    """Same random learning paths (epsilon = 1, same seed), alpha = 1, gamma = 0.9: episodes until
    Q = Q* on all state-action pairs. Replay is never slower and faster on average (measured
    9.2 against 12.35 episodes over 20 seeds; asserted on 8 seeds here)."""
    mdp, _ = q_learning_gridworld(4, 4, gamma=0.9, start="corner")
    q_star = mdp.q_values(value_iteration_vectorised(mdp, 1e-12).values)
    live = ~mdp.terminal

    def optimal(Q: np.ndarray) -> bool:
        return bool(np.abs(Q[live] - q_star[live]).max() < 1e-9)

    counts = {}
    for fn in (q_learning, experience_replay):
        counts[fn.__name__] = []
        for seed in range(8):
            r = fn(make_env(mdp, 500), episodes=500, gamma=0.9, alpha=LearningRate(1.0),
                   explorer=epsilon_greedy(1.0), rng=np.random.default_rng(seed), stop_when=optimal)
            assert optimal(r.q)
            counts[fn.__name__].append(len(r.episode_returns))
    er, plain = np.array(counts["experience_replay"]), np.array(counts["q_learning"])
    assert np.all(er <= plain)
    assert er.mean() < plain.mean()


def greedy_path(env_p: dict, policy: np.ndarray, start: int = 36) -> tuple[list[int], float]:
    s, path, ret = start, [start], 0.0
    for _ in range(100):
        _, s_next, r, done = env_p[s][int(policy[s])][0]
        s, ret = int(s_next), ret + r
        path.append(s)
        if done:
            break
    return path, ret


@pytest.mark.parametrize("seed", [0, 1])
def test_cliff_walking_q_learning_takes_the_edge_sarsa_the_safe_path(seed):
    """Sutton & Barto Example 6.6 (epsilon 0.1, alpha 0.5, 500 episodes): Q-learning's greedy path is
    the optimal one along the cliff (13 steps, return -13); SARSA learns the longer safe path away
    from the edge (return -17 here), and earns more while exploring."""
    results = {}
    for fn in (q_learning, sarsa):
        env = gym.make("CliffWalking-v1", max_episode_steps=500)
        results[fn.__name__] = fn(env, episodes=500, gamma=1.0, alpha=LearningRate(0.5),
                                  explorer=epsilon_greedy(0.1), rng=np.random.default_rng(seed))
    P = gym.make("CliffWalking-v1").unwrapped.P
    q_path, q_return = greedy_path(P, results["q_learning"].q.argmax(axis=1))
    s_path, s_return = greedy_path(P, results["sarsa"].q.argmax(axis=1))
    assert q_path == [36, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 47] and q_return == -13
    assert s_return < -13 and not set(s_path) & set(range(25, 35))  # never walks the row above the cliff
    assert s_path[-1] == 47
    online = {k: np.mean(r.episode_returns[-200:]) for k, r in results.items()}
    assert online["sarsa"] > online["q_learning"]


def random_walk_4x4():
    mdp, _ = gridworld_4x4()
    pi = uniform_random_policy(mdp)
    return mdp, pi, policy_evaluation_exact(mdp, pi)


def test_monte_carlo_and_td0_estimate_the_random_policy_of_the_4x4_gridworld():
    """Both estimates approach Figure 4.1's V (-14, -18, -20, -22) from 2000 sampled episodes.

    The random walk's returns spread widely (the values are ~-20 with a standard deviation of about
    as much), so a constant alpha leaves noise of several units; alpha decaying per visit,
    alpha_n = 1 / n^0.6, brings TD(0) within 2 of V everywhere (MC within 1.5)."""
    mdp, pi, V = random_walk_4x4()
    mc = first_visit_monte_carlo(make_env(mdp, 1000), pi, episodes=2000, gamma=1.0, rng=np.random.default_rng(0))
    assert np.abs(mc.values - V).max() < 1.5
    td = td0(make_env(mdp, 1000), pi, episodes=2000, gamma=1.0, alpha=LearningRate(1.0, "decaying", 0.6),
             rng=np.random.default_rng(0))
    assert np.abs(td.values - V).max() < 2.0
    assert np.abs(td.values - V).mean() < 1.0


class Scripted(gym.Env):
    """Two steps from state 0 back to 0 and then into the terminal state 1, reward 1 each."""

    observation_space = gym.spaces.Discrete(2)
    action_space = gym.spaces.Discrete(1)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return 0, {}

    def step(self, action):
        self.t += 1
        return (0, 1.0, False, False, {}) if self.t == 1 else (1, 1.0, True, False, {})


@pytest.mark.parametrize("trace, expected", [("accumulating", 1.0), ("replacing", 0.75)])
def test_td_lambda_traces_by_hand(trace, expected):
    """alpha 0.5, gamma 1, lambda 1, path 0 -> 0 -> end with rewards 1, 1, V = 0 at first.
    Step 1: delta = 1, e(0) = 1, V(0) = 0.5. Step 2: delta = 1 - 0.5 = 0.5; accumulating
    e(0) = 1 + 1 = 2 gives V(0) = 0.5 + 0.5 * 0.5 * 2 = 1.0; replacing e(0) = 1 gives 0.75."""
    r = td_lambda(Scripted(), np.ones((2, 1)), episodes=1, gamma=1.0, alpha=LearningRate(0.5), lambda_=1.0,
                  trace=trace, rng=np.random.default_rng(0))
    assert r.values[0] == pytest.approx(expected)


def test_td_lambda_0_is_td0_and_traces_estimate_the_random_walk():
    mdp, pi, V = random_walk_4x4()
    kw = dict(episodes=300, gamma=1.0, alpha=LearningRate(0.02))
    a = td0(make_env(mdp, 1000), pi, rng=np.random.default_rng(5), **kw).values
    b = td_lambda(make_env(mdp, 1000), pi, lambda_=0.0, rng=np.random.default_rng(5), **kw).values
    np.testing.assert_allclose(a, b, atol=1e-12)
    for trace in ("accumulating", "replacing"):
        est = td_lambda(make_env(mdp, 1000), pi, episodes=1500, gamma=1.0, alpha=LearningRate(1.0, "decaying", 0.7),
                        lambda_=0.8, trace=trace, rng=np.random.default_rng(0)).values
        assert np.abs(est - V).max() < 2.0, trace


def test_boltzmann_prefers_better_actions():
    rng = np.random.default_rng(0)
    act = boltzmann(1.0)
    picks = np.bincount([act(np.array([0.0, np.log(3.0)]), rng) for _ in range(4000)], minlength=2) / 4000
    assert picks[1] == pytest.approx(0.75, abs=0.03)  # e^ln3 / (1 + e^ln3)


def test_q_learning_with_boltzmann_and_decaying_alpha_solves_the_4x3_world():
    mdp, _ = gridworld_4x3(slip=0.2)
    r = q_learning(make_env(mdp, 100), episodes=3000, gamma=0.99, alpha=LearningRate(1.0, "decaying", 0.6),
                   explorer=boltzmann(0.05), rng=np.random.default_rng(0))
    v_star = value_iteration_vectorised(mdp, 1e-10).values
    start = int(np.argmax(mdp.start))
    assert r.values[start] == pytest.approx(v_star[start], abs=0.1)


def test_certainty_equivalence_estimates_the_slip_and_plans_the_optimal_policy():
    """Lecture 002: P_sa(s') = #(a in s -> s') / #(a in s). Random exploration on the 4x3 world with
    slip 0.2 recovers P(north -> above) = 0.8 and the optimal greedy policy."""
    mdp, layout = gridworld_4x3(slip=0.2)
    r = certainty_equivalence(make_env(mdp, 100), episodes=400, gamma=0.99, explorer=epsilon_greedy(1.0),
                              rng=np.random.default_rng(0), replan_every=400)
    estimate = r.extras["model"].mdp(0.99)
    start, above = layout.cell_state[2, 0], layout.cell_state[1, 0]
    assert estimate.P[start, NORTH, above] == pytest.approx(0.8, abs=0.05)
    optimal = value_iteration_vectorised(mdp, 1e-10)
    live = np.flatnonzero(layout.cell_state.ravel() >= 0)
    cells = [s for s in layout.cell_state.ravel()[live] if s not in (3, 6)]  # not the exits
    q_true = mdp.q_values(optimal.values)
    clear = [s for s in cells if np.sort(q_true[s])[-1] - np.sort(q_true[s])[-2] > 0.01]
    # near ties excluded: the 0.69 state (NORTH 0.7143 vs WEST 0.7138), the 0.49 state (WEST vs SOUTH)
    assert len(clear) == len(cells) - 2
    assert np.array_equal(r.q.argmax(axis=1)[clear], optimal.policy[clear])
    np.testing.assert_allclose(r.values[cells], optimal.values[cells], atol=0.05)


def test_backstep_punishment_reward():
    """r_BP: 100 into the goal, -1 for a step straight back, 0 else (lecture 000)."""
    mdp, _ = q_learning_gridworld(4, 4, gamma=0.9, start="corner")
    env = BackstepPunishment(make_env(mdp))
    env.reset(seed=0)
    rewards = [env.step(a)[1] for a in (EAST, WEST, EAST, NORTH, NORTH, NORTH, EAST, EAST)]
    assert rewards == [0, -1, -1, 0, 0, 0, 0, 100]


def test_reward_distance_reduction_rewards_and_the_loop_it_creates():
    """r_RDR: 100 into the goal, 50 for getting closer, 0 else (lecture 000). With gamma 0.9 it makes the
    optimal policy circle: +50, 0, +50, ... is worth 50 / (1 - 0.81) = 263 > 100, so the greedy
    policy of the shaped world never enters G. Not on the slide; see shaping.py."""
    mdp, layout = q_learning_gridworld(4, 4, gamma=0.9, start="corner")
    shaped = reward_distance_reduction(mdp, layout.coords(mdp.n_states), mdp.info["goal"])
    s1, s2 = slide_state(mdp, "S1"), slide_state(mdp, "S2")
    assert shaped.R[s1, EAST, s2] == 50 and shaped.R[s2, WEST, s1] == 0
    assert shaped.R[slide_state(mdp, "S15"), EAST, mdp.info["goal"]] == 100
    policy = value_iteration_vectorised(shaped, 1e-9).policy
    s, visited = s1, []
    for _ in range(50):
        s = int(np.argmax(mdp.P[s, policy[s]]))
        visited.append(s)
    assert mdp.info["goal"] not in visited
    plain = value_iteration_vectorised(mdp, 1e-9).policy
    s = s1
    for _ in range(6):
        s = int(np.argmax(mdp.P[s, plain[s]]))
    assert s == mdp.info["goal"]
