"""PEGASUS makes the objective deterministic, LWLR recovers a known linear system, the
rotorcraft env (checker, seeds) and the pilot -> model -> controller pipeline in miniature."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from orbcatch.robots.helicopter import DT, HelicopterEnv, hover_reward
from orbcatch.robots.hover_control import (
    GAIN_HIGH,
    PILOT_GAINS,
    fly,
    hover_action,
    pilot_data,
    position_error,
)
from orbcatch.robots.hover_search import model_rollout, search, true_rollout
from orbcatch.robots.lwlr import LWLR, LearnedHelicopter
from orbcatch.robots.pegasus import FreshNoise, Pegasus, Scenarios, finite_difference_ascent


def test_lwlr_recovers_a_known_linear_system():
    """y = A x + b, noise-free: every local fit is the global line, so LWLR predicts it to 1e-8
    anywhere (here at queries far from the data's centre, too)."""
    rng = np.random.default_rng(0)
    A = np.array([[1.0, -2.0, 0.5], [0.0, 3.0, -1.0]])
    b = np.array([0.3, -0.7])
    X = rng.normal(size=(400, 3))
    model = LWLR(X, X @ A.T + b, tau=0.5)
    Q = np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 2.0], [2.5, 0.3, -1.2]])
    np.testing.assert_allclose(model.predict(Q), Q @ A.T + b, atol=1e-8)
    np.testing.assert_allclose(model.predict(Q[:1])[0], b, atol=1e-8)  # the constant term


def test_lwlr_follows_a_curve_where_one_line_cannot():
    """y = sin(2x) on [-2, 2]: the local fits' error is far below the global line's.  A local line
    of kernel width h = 0.1 * std(x) = 0.115 misses a curve by about |f''| h^2 / 2 = 4 * 0.0133 / 2
    = 0.027 at its most curved; the one line misses by more than 0.5."""
    rng = np.random.default_rng(1)
    X = rng.uniform(-2, 2, (300, 1))
    Y = np.sin(2 * X)
    Q = np.linspace(-1.8, 1.8, 50)[:, None]
    local = np.abs(LWLR(X, Y, tau=0.1).predict(Q) - np.sin(2 * Q)).max()
    beta, *_ = np.linalg.lstsq(np.hstack([np.ones((300, 1)), X]), Y, rcond=None)
    line = np.abs(np.hstack([np.ones((50, 1)), Q]) @ beta - np.sin(2 * Q)).max()
    assert local < 0.05 and line > 0.5


def noisy_rollout(theta, starts, xi):
    """A toy stochastic simulator: s_t+1 = s_t + theta + xi_t; return = -sum s_t^2."""
    s, total = starts[:, 0].copy(), np.zeros(len(starts))
    for t in range(xi.shape[1]):
        s = s + theta[0] + xi[:, t, 0]
        total -= s ** 2
    return total


def starts(rng, m):
    return rng.uniform(-1, 1, (m, 1))


def test_pegasus_value_is_deterministic_bit_for_bit():
    scenarios = Scenarios.draw(5, 20, 1, starts, np.random.default_rng(0))
    J = Pegasus(noisy_rollout, scenarios)
    theta = np.array([0.05])
    first = J(theta)
    assert J(theta) == first and J(theta.copy()) == first  # ==, not approx
    assert Pegasus(noisy_rollout, Scenarios.draw(5, 20, 1, starts, np.random.default_rng(0)))(theta) == first


def test_fresh_noise_value_is_not():
    J = FreshNoise(noisy_rollout, 5, 20, 1, starts, np.random.default_rng(0))
    values = [J(np.array([0.05])) for _ in range(3)]
    assert len(set(values)) == 3
    assert np.std(values) > 1.0  # the Monte-Carlo error of 5 rollouts is large here


def test_finite_differences_on_pegasus_find_the_toy_optimum():
    """With a deterministic objective, gradient ascent drives theta towards the drift that
    cancels the scenarios' mean noise, theta* near 0; from 0.4 in 60 evaluations."""
    J = Pegasus(noisy_rollout, Scenarios.draw(8, 20, 1, starts, np.random.default_rng(0)))
    path = finite_difference_ascent(J, np.array([0.4]), 60, delta=0.01, step=0.1, low=-1, high=1)
    assert abs(path[-1][1][0]) < 0.05 and J(path[-1][1]) > J(np.array([0.4]))


def test_helicopter_env_passes_the_checker_and_is_seeded():
    check_env(HelicopterEnv(), skip_render_check=True)
    a = fly(PILOT_GAINS, 3, 50, 3.0, 0.2)["states"]
    b = fly(PILOT_GAINS, 3, 50, 3.0, 0.2)["states"]
    c = fly(PILOT_GAINS, 4, 50, 3.0, 0.2)["states"]
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_hover_reward_and_the_physics_of_one_step():
    """At the target, level, still: reward 0.  Full collective for one step from rest, no wind:
    dvz = (1.5 m g - m g) / m * dt = 0.5 * 9.81 * 0.02."""
    assert hover_reward(np.array([0, 2.0, 0, 0, 0, 0]), np.zeros(2))[0] == 0.0
    env = HelicopterEnv(wind_std=0.0)
    env.reset(options={"start": np.array([0, 2.0, 0, 0, 0, 0])})
    env.step(np.array([1.0, 0.0]))
    assert env.state()[4] == pytest.approx(0.5 * 9.81 * DT, rel=1e-6)


def test_the_controller_steers_back_towards_the_target():
    """Right of the target: tilt left (theta_des > 0, cyclic > 0); below it: more collective."""
    a = hover_action(PILOT_GAINS, np.array([[0.5, 1.5, 0, 0, 0, 0]]))[0]
    assert a[0] == pytest.approx(PILOT_GAINS[4] * 0.5) and a[1] == pytest.approx(PILOT_GAINS[2] * 0.1 * 0.5)


def test_the_pipeline_in_miniature_beats_the_pilot_in_the_true_world():
    """30 s of pilot data -> LWLR model -> PEGASUS hill climbing (30 evaluations x 4 scenarios x
    60 steps) -> the found gains fly 3 s in the true world, on 4 held-out scenarios."""
    S, A, S2 = pilot_data(30, 3.0, 0.2, seed=0)
    model = LearnedHelicopter(S, A, S2, max_points=400)
    assert model.noise_std.shape == (3,) and (model.noise_std < 0.05).all()
    u, path = search(model_rollout(model, 60), "hill_climbing", "pegasus", 4, 30, 60, 0, PILOT_GAINS / GAIN_HIGH)
    assert path[-1][0] == 30
    sc = Scenarios.draw(4, 150, 3, lambda rng, m: np.tile([0.4, 1.6, 0, 0, 0, 0], (m, 1)), np.random.default_rng(5))
    true = true_rollout(3.0, 150)
    found, pilot = true(u, sc.starts, sc.xi).mean(), true(PILOT_GAINS / GAIN_HIGH, sc.starts, sc.xi).mean()
    assert found > pilot, (found, pilot)
    assert position_error(fly(u * GAIN_HIGH, 9, 150, 3.0)["states"]) < position_error(
        fly(PILOT_GAINS, 9, 150, 3.0)["states"])
