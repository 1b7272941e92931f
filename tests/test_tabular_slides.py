"""The numbers printed on the lecture slides, reproduced by the DP code (issue 5, 'What it must show')."""

from __future__ import annotations

import numpy as np
import pytest

from orbcatch.tabular.dp import policy_evaluation, policy_iteration, uniform_random_policy, value_iteration
from orbcatch.tabular.dp_vectorised import (
    policy_evaluation_exact,
    policy_iteration_vectorised,
    value_iteration_vectorised,
)
from orbcatch.tabular.gridworlds import gridworld_4x3, gridworld_4x4

NORTH, EAST, SOUTH, WEST = range(4)

# Lecture 002's tables, rows top to bottom; None is the wall, +1 / -1 the exits.
TABLE_08_099 = [[0.86, 0.90, 0.93, 1], [0.82, None, 0.69, -1], [0.78, 0.75, 0.71, 0.49]]
TABLE_099_099 = [[0.91, 0.94, 0.97, 1], [0.88, None, 0.93, -1], [0.85, 0.87, 0.90, 0.86]]
TABLE_08_09 = [[0.58, 0.70, 0.82, 1], [0.48, None, 0.52, -1], [0.39, 0.34, 0.41, 0.20]]
TABLE_05_099 = [[0.70, 0.78, 0.83, 1], [0.65, None, 0.69, -1], [0.57, 0.52, 0.53, 0.43]]


def grid_of(values: np.ndarray, layout) -> list[list[float | None]]:
    return [[None if s < 0 else float(values[s]) for s in row] for row in layout.cell_state]


def solve_4x3(slip: float, gamma: float) -> tuple[np.ndarray, object, object]:
    mdp, layout = gridworld_4x3(slip=slip, gamma=gamma)
    return value_iteration(mdp, theta=1e-12).values, mdp, layout


def assert_table(values: np.ndarray, layout, slide: list, skip: tuple = ()) -> None:
    ours = grid_of(values, layout)
    for r, row in enumerate(slide):
        for c, expected in enumerate(row):
            if expected is None or (r, c) in skip:
                continue
            assert round(ours[r][c], 2) == pytest.approx(expected, abs=1e-9), f"cell ({r}, {c}): {ours[r][c]:.4f}"


@pytest.mark.parametrize("slip, gamma, slide", [(0.2, 0.99, TABLE_08_099), (0.01, 0.99, TABLE_099_099)])
def test_4x3_tables_match_the_slide_to_two_decimals(slip, gamma, slide):
    """P_SA ~ {0.8, 0.1, 0.1} and {0.99, 0.005, 0.005} (slip 0.2 and 0.01), gamma 0.99, R(s) = -0.02."""
    values, _, layout = solve_4x3(slip, gamma)
    assert_table(values, layout, slide)


def test_4x3_gamma_09_table_and_the_one_misprint_on_the_slide():
    """gamma 0.9, P_SA ~ {0.8, 0.1, 0.1}: every entry matches except the state left of -1.

    The slide prints 0.52 there; the code gives 0.5292. The slide is wrong: its own neighbours
    give the same answer. Going NORTH from that state, V = -0.02 + 0.9 (0.8 * 0.82 + 0.1 V + 0.1 * (-1)),
    so V = 0.4804 / 0.91 = 0.528, i.e. 0.53. Every other entry of the table is rounded, not truncated
    (0.577 prints as 0.58), so 0.52 is not a rounding convention either.
    """
    values, _, layout = solve_4x3(0.2, 0.9)
    assert_table(values, layout, TABLE_08_09, skip=((1, 2),))
    v = grid_of(values, layout)[1][2]
    assert v == pytest.approx(0.52915, abs=1e-5)
    assert (-0.02 + 0.9 * (0.8 * 0.82 + 0.1 * -1)) / (1 - 0.9 * 0.1) == pytest.approx(0.528, abs=1e-3)


def test_4x3_sloppy_robot_table_has_two_slide_errors():
    """{0.5, 0.25, 0.25} ('the robot is very sloppy'): 10 of 12 entries match; two do not.

    * Left of -1 the slide prints 0.69, the code 0.628. 0.69 is the entry of the {0.8, 0.1, 0.1}
      table copied over: with the slide's own neighbours (0.83 above, 0.53 below) the best action
      (WEST, into the wall) gives V = (-0.02 + 0.99 (0.25 * 0.83 + 0.25 * 0.53)) / (1 - 0.99 * 0.5) = 0.627.
    * Left of +1 the slide prints 0.83, the code 0.838 (0.84): the slide truncated this one.
    """
    values, mdp, layout = solve_4x3(0.5, 0.99)
    assert_table(values, layout, TABLE_05_099, skip=((1, 2), (0, 2)))
    grid = grid_of(values, layout)
    assert grid[1][2] == pytest.approx(0.62846, abs=1e-5)
    assert grid[0][2] == pytest.approx(0.83793, abs=1e-5)
    assert (-0.02 + 0.99 * (0.25 * 0.83 + 0.25 * 0.53)) / (1 - 0.99 * 0.5) == pytest.approx(0.627, abs=1e-3)


def test_going_west_is_optimal_in_the_071_state():
    """Slide 'GOING WEST IS OPTIMAL': from the bottom-row state worth 0.71, NORTH gives
    0.8 * 0.69 + 0.1 * 0.75 + 0.1 * 0.49 = 0.676 and WEST 0.8 * 0.75 + 0.1 * 0.71 + 0.1 * 0.69 = 0.74.

    Both sums are right with the table's rounded entries. With the unrounded values they are
    0.6737 and 0.7361; the order, and so the greedy action WEST, is the same.
    """
    values, mdp, layout = solve_4x3(0.2, 0.99)
    s = layout.cell_state[2, 2]
    assert round(values[s], 2) == 0.71
    expected_next = mdp.P[s] @ values  # sum_s' P_sa(s') V(s'), per action
    assert expected_next[NORTH] == pytest.approx(0.6737, abs=1e-4)
    assert expected_next[WEST] == pytest.approx(0.7361, abs=1e-4)
    rounded = np.round(values, 2)
    assert mdp.P[s, NORTH] @ rounded == pytest.approx(0.676, abs=1e-9)
    assert mdp.P[s, WEST] @ rounded == pytest.approx(0.74, abs=1e-9)
    assert value_iteration(mdp, 1e-12).policy[s] == WEST
    assert values[s] == pytest.approx(-0.02 + 0.99 * expected_next.max(), abs=1e-10)  # V = R(s) + gamma max


def test_4x3_slip_semantics():
    """slip is the total probability of moving to either side: 0.2 -> {0.8, 0.1, 0.1} as on the slide,
    e.g. P_{s00, north}(s10) = 0.8, P(s01) = 0.1, P(s00) = 0.1 (the west slip hits the border)."""
    mdp, layout = gridworld_4x3(slip=0.2)
    start, above, right = layout.cell_state[2, 0], layout.cell_state[1, 0], layout.cell_state[2, 1]
    assert mdp.P[start, NORTH, above] == pytest.approx(0.8)
    assert mdp.P[start, NORTH, right] == pytest.approx(0.1)
    assert mdp.P[start, NORTH, start] == pytest.approx(0.1)


def test_4x3_all_solvers_agree():
    mdp, _ = gridworld_4x3(slip=0.2)
    reference = value_iteration(mdp, 1e-12).values
    for values in (value_iteration_vectorised(mdp, 1e-12).values, policy_iteration(mdp, 1e-12).values,
                   policy_iteration_vectorised(mdp).values):
        np.testing.assert_allclose(values, reference, atol=1e-9)


# Sutton & Barto Figure 4.1 (lecture 000 'Iterative Policy-Evaluation for the Gridworld'), two-array sweeps.
FIG_4_1 = {
    1: [[0, -1, -1, -1], [-1, -1, -1, -1], [-1, -1, -1, -1], [-1, -1, -1, 0]],
    2: [[0, -1.75, -2, -2], [-1.75, -2, -2, -2], [-2, -2, -2, -1.75], [-2, -2, -1.75, 0]],
    3: [[0, -2.4, -2.9, -3.0], [-2.4, -2.9, -3.0, -2.9], [-2.9, -3.0, -2.9, -2.4], [-3.0, -2.9, -2.4, 0]],
    10: [[0, -6.1, -8.4, -9.0], [-6.1, -7.7, -8.4, -8.4], [-8.4, -8.4, -7.7, -6.1], [-9.0, -8.4, -6.1, 0]],
}
V_RANDOM = [[0, -14, -20, -22], [-14, -18, -20, -20], [-20, -20, -18, -14], [-22, -20, -14, 0]]


@pytest.mark.parametrize("k", sorted(FIG_4_1))
def test_4x4_random_policy_iterates_match_figure_4_1(k):
    """V_k of the random policy. The book prints -1.7 at k = 2; the exact value is -1.75
    ((-1 - 2 - 2 - 2) / 4), so the figure rounds that half toward zero; asserted to 0.05 here."""
    mdp, _ = gridworld_4x4()
    V = policy_evaluation(mdp, uniform_random_policy(mdp), 0.0, in_place=False, max_sweeps=k).values
    np.testing.assert_allclose(V.reshape(4, 4), FIG_4_1[k], atol=0.05)


def test_4x4_random_policy_converges_to_textbook_values():
    mdp, _ = gridworld_4x4()
    pi = uniform_random_policy(mdp)
    for V in (policy_evaluation(mdp, pi, 1e-10).values, policy_evaluation(mdp, pi, 1e-10, in_place=False).values,
              policy_evaluation_exact(mdp, pi)):
        np.testing.assert_allclose(np.round(V.reshape(4, 4)), V_RANDOM, atol=1e-9)
        assert abs(V[1] - (-14)) < 1e-6


def test_4x4_greedy_policy_is_optimal_from_k_3():
    """Lecture 000: 'The greedy policy for V_k(s) is optimal for k >= 3' (and not yet at k = 2).
    All actions tied for the max in V_k must be optimal actions (Q* within 1e-9 of V*)."""
    mdp, _ = gridworld_4x4()
    q_star = mdp.q_values(value_iteration_vectorised(mdp, 1e-12).values)
    optimal = np.isclose(q_star, q_star.max(axis=1, keepdims=True))
    live = ~mdp.terminal

    def greedy_is_optimal(k: int) -> bool:
        V = policy_evaluation(mdp, uniform_random_policy(mdp), 0.0, in_place=False, max_sweeps=k).values
        q = mdp.q_values(V)
        greedy = np.isclose(q, q.max(axis=1, keepdims=True))
        return bool(np.all(~greedy[live] | optimal[live]))

    assert [greedy_is_optimal(k) for k in range(1, 8)] == [False, False, True, True, True, True, True]
