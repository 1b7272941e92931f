"""Ferrari-Canny epsilon in 2-D against hand-worked grasps, and the simulated box grasp against them.

Two opposing contacts at (-a, 0) and (a, 0) with inward normals (1, 0), (-1, 0) and friction mu give the
edge wrenches (f_x, f_y, tau / r) = (1, +-mu, -+k) and (-1, +-mu, +-k), k = a mu / r: a tetrahedron
symmetric about the origin whose four faces all lie at distance

    epsilon = mu k / sqrt(mu^2 k^2 + k^2 + mu^2)

(face through (1, mu, -k), (1, -mu, k), (-1, mu, k): normal (mu k, k, mu), offset mu k). With r = a
(k = mu) this is mu / sqrt(mu^2 + 2): 1/3 for mu = 0.5.
"""

from __future__ import annotations

import numpy as np
import pytest

from orbcatch.grasping.hand import Hand
from orbcatch.grasping.quality import contact_wrenches, ferrari_canny_epsilon, force_closure
from orbcatch.grasping.shapes import object_spec
from orbcatch.grasping.world import Physics, simulate_grasp


def opposing(a: float = 4.0):
    return np.array([(-a, 0.0), (a, 0.0)]), np.array([(1.0, 0.0), (-1.0, 0.0)])


def hand_epsilon(mu: float, k: float) -> float:
    return mu * k / np.sqrt(mu**2 * k**2 + k**2 + mu**2)


def test_edge_wrenches_by_hand():
    p, n = opposing(4.0)
    w = contact_wrenches(p, n, mu=0.5, r=4.0)
    # contact 1: f = (1, +-0.5), tau = p_x f_y - p_y f_x = -4 * (+-0.5) = -+2, / r = -+0.5
    assert w.tolist() == [[1.0, 0.5, -0.5], [-1.0, -0.5, -0.5], [1.0, -0.5, 0.5], [-1.0, 0.5, 0.5]]


def test_two_opposing_contacts_with_friction_give_one_third():
    p, n = opposing(4.0)
    assert ferrari_canny_epsilon(p, n, mu=0.5, r=4.0) == pytest.approx(1 / 3, abs=1e-12)
    assert ferrari_canny_epsilon(p, n, mu=0.3, r=4.0) == pytest.approx(0.3 / np.sqrt(0.09 + 2), abs=1e-12)
    assert ferrari_canny_epsilon(p, n, mu=0.5, r=5.0) == pytest.approx(hand_epsilon(0.5, 0.4), abs=1e-12)  # 0.29814


def test_two_contacts_on_the_same_side_give_zero():
    p, n = np.array([(-4.0, 1.0), (-4.0, -1.0)]), np.array([(1.0, 0.0), (1.0, 0.0)])
    assert ferrari_canny_epsilon(p, n, mu=0.5, r=4.0) == 0.0  # every wrench has f_x = 1: the origin is outside
    assert not force_closure(p, n, mu=0.5, r=4.0)


def test_no_friction_two_contacts_are_not_force_closure():
    p, n = opposing(4.0)
    assert ferrari_canny_epsilon(p, n, mu=0.0, r=4.0) == 0.0  # the hull is a segment: no ball inside


def test_more_friction_means_more_quality():
    p, n = opposing(4.0)
    values = [ferrari_canny_epsilon(p, n, mu, 4.0) for mu in (0.1, 0.3, 0.5, 0.9)]
    assert values == sorted(values) and values[0] > 0


def test_simulated_box_grasp_matches_the_hand_computation():
    """The parallel gripper closing across the 8 x 6 box's short side: contacts at (0, -+3), r = 5 (the
    box's half-diagonal), so k = 3 * 0.5 / 5 = 0.3 and epsilon = 0.15 / sqrt(0.0225 + 0.09 + 0.25) = 0.2491."""
    result = simulate_grasp(object_spec("box"), (0.0, 0.0, 0.0), Hand("parallel"), (0.0, 0.0, np.pi / 2),
                            physics=Physics(mu=0.5))
    assert result.placed and result.n_contacts == 2
    assert np.sort(np.abs(result.points[:, 1])) == pytest.approx([3.0, 3.0], abs=0.05)
    assert result.quality == pytest.approx(hand_epsilon(0.5, 0.3), abs=2e-3)
    assert result.shift < 0.05 and abs(result.rotation) < 1e-3  # a centred grasp does not move the box
