"""Reward shaping terms against hand computations, and their effect through the env."""

import gymnasium as gym
import pytest

import orbcatch
from orbcatch.envs.rewards import RewardShaper


def test_distance_reduction_is_one_when_closer():
    shaper = RewardShaper({"distance": 0.5}, gamma=0.99, arena_width=400)
    assert shaper(1, x=200, x_next=190, target=100, target_next=100, terminated=False) == 0.5
    assert shaper(2, x=200, x_next=210, target=100, target_next=100, terminated=False) == 0.0
    assert shaper(0, x=200, x_next=200, target=None, target_next=None, terminated=False) == 0.0


def test_backstep_punishes_reversing_the_last_move():
    shaper = RewardShaper({"backstep": 1.0}, gamma=0.99, arena_width=400)
    assert shaper(1, 200, 190, 0, 0, False) == 0.0  # first move LEFT
    assert shaper(0, 190, 190, 0, 0, False) == 0.0  # NOOP keeps the memory of LEFT
    assert shaper(1, 190, 180, 0, 0, False) == 0.0  # LEFT again
    assert shaper(1 * -1, 180, 190, 0, 0, False) == -1.0  # RIGHT after LEFT: a backstep


def test_potential_based_term_is_gamma_phi_next_minus_phi():
    shaper = RewardShaper({"potential": 2.0}, gamma=0.9, arena_width=400)
    # Phi(s) = -|200 - 100| / 400 = -0.25, Phi(s') = -|150 - 100| / 400 = -0.125
    expected = 2.0 * (0.9 * -0.125 - -0.25)
    assert shaper(1, 200, 150, 100, 100, False) == pytest.approx(expected)
    # terminal state: Phi(s') = 0
    assert shaper(1, 200, 150, 100, 100, True) == pytest.approx(2.0 * 0.25)


def test_potential_shaping_telescopes_over_an_episode():
    """With gamma = 1, sum_t F_t = Phi(s_T) - Phi(s_0) (Ng et al. 1999)."""
    shaper = RewardShaper({"potential": 1.0}, gamma=1.0, arena_width=400)
    xs = [200, 180, 170, 190, 230, 260]
    total = sum(shaper(1, a, b, 120, 120, False) for a, b in zip(xs, xs[1:]))
    assert total == pytest.approx(shaper.potential(260, 120) - shaper.potential(200, 120))


def test_step_cost_and_weights_through_the_env():
    plain = gym.make(orbcatch.ENV_ID, level=1, obs_type="state")
    shaped = gym.make(orbcatch.ENV_ID, level=1, obs_type="state", shaping={"step_cost": 0.01})
    plain.reset(seed=0)
    shaped.reset(seed=0)
    for _ in range(50):
        _, r1, *_, i1 = plain.step(2)
        _, r2, *_, i2 = shaped.step(2)
        assert r2 == pytest.approx(r1 - 0.01)
        assert i1["game_score"] == i2["game_score"]  # the game score never sees shaping


def test_gamma_out_of_range_is_refused():
    with pytest.raises(ValueError, match="gamma = 1.5 is out of range"):
        RewardShaper({}, gamma=1.5, arena_width=400)
