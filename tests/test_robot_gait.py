"""Kohl & Stone's gradient estimate with hand-computed numbers, the search methods on a known
quadratic, the gait's kinematics and the quadruped env (checker, seeds, a physics fuzz)."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orbcatch.robots.gait import DEFAULT, HIGH, LOW, NAMES, Gait, check_gait, foot_in_locus, leg_fk, leg_ik
from orbcatch.robots.gait_search import to_physical, to_unit, walking_trial
from orbcatch.robots.policy_search import METHODS, kohl_stone, kohl_stone_gradient
from orbcatch.robots.quadruped import QuadrupedEnv


def quadratic(x: np.ndarray) -> float:
    """J(x) = -(x_1 - 1)^2 - 2 x_2^2: maximum at (1, 0), gradient at 0 = (2, 0)."""
    return float(-(x[0] - 1.0) ** 2 - 2.0 * x[1] ** 2)


def test_gradient_estimate_on_a_quadratic_by_hand():
    """theta = (0, 0), eps = 0.5, four perturbations (signs by hand):
    R1 (+,+) -> J(0.5, 0.5) = -0.75     R2 (+,0) -> J(0.5, 0) = -0.25
    R3 (-,-) -> J(-0.5,-0.5) = -2.75    R4 (0,-) -> J(0, -0.5) = -1.5
    theta_1: Avg+ = (-0.75 - 0.25)/2 = -0.5, Avg0 = -1.5, Avg- = -2.75 -> A_1 = -0.5 + 2.75 = 2.25
    theta_2: Avg+ = -0.75, Avg0 = -0.25 (best of the three), Avg- = -2.125 -> A_2 = 0."""
    signs = np.array([[1, 1], [1, 0], [-1, -1], [0, -1]])
    scores = np.array([quadratic(0.5 * s) for s in signs])
    assert scores.tolist() == [-0.75, -0.25, -2.75, -1.5]
    assert kohl_stone_gradient(signs, scores).tolist() == [2.25, 0.0]


def test_gradient_is_zero_without_a_contrast():
    """No '-' perturbation of theta_2 at all: nothing to compare, A_2 = 0."""
    signs = np.array([[1, 1], [-1, 0], [-1, 1]])
    A = kohl_stone_gradient(signs, np.array([3.0, 1.0, 2.0]))
    assert A.tolist() == [3.0 - 1.5, 0.0]


def test_one_iteration_is_a_normalised_step_of_size_eta():
    """t = 15, repeats = 3, eps = 0.05, eta = 0.1 from (0.3, 0.5): one iteration = 45 evaluations
    and moves the policy by exactly eta along A/|A| (recomputed here from the same signs)."""
    x0, eps, eta = np.array([0.3, 0.5]), 0.05, 0.1
    trace = kohl_stone(quadratic, x0, 45, np.random.default_rng(7), eps=eps, eta=eta)
    signs = np.random.default_rng(7).integers(-1, 2, size=(15, 2))
    A = kohl_stone_gradient(signs, np.array([quadratic(x0 + eps * s) for s in signs]))
    assert trace.evaluations == [0, 45]
    assert np.linalg.norm(trace.best - x0) == pytest.approx(eta)
    np.testing.assert_allclose(trace.best, x0 + eta * A / np.linalg.norm(A))
    assert A[0] > 0 and A[1] < 0  # uphill: towards (1, 0)


@pytest.mark.parametrize("name", sorted(METHODS))
def test_every_method_climbs_the_quadratic(name):
    """900 evaluations from (0.2, 0.6) (J = -1.36) on the noise-free quadratic, clipped to [0, 1]^2."""
    trace = METHODS[name](quadratic, np.array([0.2, 0.6]), 900, np.random.default_rng(0))
    assert trace.evaluations[-1] <= 900
    assert quadratic(trace.best) > -0.05, (name, trace.best)


def test_leg_inverse_kinematics_round_trip():
    for x, z in [(0.05, -0.3), (-0.1, -0.25), (0.0, -0.39), (0.12, -0.2)]:
        hip, knee = leg_ik(x, z)
        assert knee <= 0
        np.testing.assert_allclose(leg_fk(hip, knee), (x, z), atol=1e-12)


def test_the_locus_is_a_stance_line_and_a_half_ellipse():
    """centre 0.02, lift 0.05, body height 0.3, length 0.1, no skew, ground fraction 0.6."""
    args = dict(centre_x=0.02, lift=0.05, body_height=0.3, length=0.1, skew=0.0, ground_fraction=0.6)
    assert foot_in_locus(0.0, **args) == pytest.approx((0.07, -0.3))    # stance starts in front
    assert foot_in_locus(0.3, **args) == pytest.approx((0.02, -0.3))    # half-way through stance
    assert foot_in_locus(0.8, **args) == pytest.approx((0.02, -0.25))   # top of the swing
    assert foot_in_locus(0.6, **args) == pytest.approx((-0.03, -0.3))   # lift-off behind


def test_gait_ranges_and_unit_coordinates():
    assert len(NAMES) == 12 and (LOW <= DEFAULT).all() and (DEFAULT <= HIGH).all()
    np.testing.assert_allclose(to_physical(to_unit(DEFAULT)), DEFAULT)
    assert to_physical(np.zeros(12)).tolist() == LOW.tolist()
    targets = Gait(DEFAULT).joint_targets(0.1)
    assert targets.shape == (8,) and np.isfinite(targets).all()
    assert check_gait(HIGH).tolist() == HIGH.tolist()


def test_env_passes_the_gymnasium_checker():
    check_env(QuadrupedEnv(), skip_render_check=True)


def test_env_is_deterministic_under_a_seed():
    def rollout(seed: int) -> np.ndarray:
        env = QuadrupedEnv()
        obs = [env.reset(seed=seed)[0]]
        rng = np.random.default_rng(0)
        for _ in range(40):
            obs.append(env.step(rng.uniform(-1, 1, 8).astype(np.float32))[0])
        return np.array(obs)

    a, b, c = rollout(3), rollout(3), rollout(4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_the_hand_set_gait_walks_forward():
    """The starting gait: stroke 0.06 m per 0.6 x 0.5 s of stance -> about 0.2 m/s, upright."""
    trial = walking_trial(DEFAULT, seed=0)
    assert trial["fallen"] == 0.0
    assert 0.12 < trial["speed"] < 0.3


def test_render_is_an_rgb_frame():
    env = QuadrupedEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (200, 320, 3) and frame.dtype == np.uint8 and frame.std() > 5


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.floats(0.0, 1.0), min_size=12, max_size=12), st.integers(0, 2**16))
def test_physics_stays_finite_for_random_gaits(u, seed):
    """Any gait inside the physical box, any seed: a 1 s trial keeps every state number finite."""
    env = QuadrupedEnv(push_std=0.5)
    trial = walking_trial(to_physical(np.array(u)), seed, duration=1.0, warmup=0.2, env=env)
    assert np.isfinite(trial["speed"]) and abs(trial["speed"]) < 10
    assert np.isfinite(env.walker.state()).all()
