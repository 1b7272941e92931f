"""The crawler and the car: Gymnasium's checker, seeds, the depth regression, PEGASUS on forests."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from orbcatch.robots.car import N_STRIPES, CarEnv, stripe_depths
from orbcatch.robots.crawler import CrawlerEnv, hand_written_gait
from orbcatch.robots.obstacle import HAND_WRITTEN, HIGH, LOW, DepthRegression, draw_scenarios, scenario_value


@pytest.mark.parametrize("make", [CrawlerEnv, CarEnv], ids=["crawler", "car"])
def test_envs_pass_the_gymnasium_checker(make):
    check_env(make(), skip_render_check=True)


def test_crawler_is_deterministic_and_its_table_is_the_slides():
    def rollout(seed):
        env = CrawlerEnv()
        s, _ = env.reset(seed=seed)
        out = [s]
        for a in [1, 3, 0, 2] * 3:
            s, r, *_ = env.step(a)
            out += [s, r]
        return out

    assert rollout(2) == rollout(2) and rollout(2) != rollout(5)
    env = CrawlerEnv()
    assert env.observation_space.n == 16 and env.action_space.n == 4  # 16 rows x (1st UP, 1st, 2nd UP, 2nd)
    assert hand_written_gait(4) == [1, 1, 1, 3, 3, 3, 0, 0, 0, 2, 2, 2]


def test_the_hand_written_crawl_moves_forward():
    env = CrawlerEnv()
    env.reset(seed=0)
    cycle, distance = hand_written_gait(4), 0.0
    for k in range(24):
        distance += env.step(cycle[k % 12])[1]
    assert distance > 3.0  # cm in two cycles


def test_stripe_depths_by_hand():
    """One tree of radius 1 at 6 m straight ahead: the centre stripes see 5 m, the edges see nothing."""
    depth, radius = stripe_depths(0.0, 0.0, 0.0, np.array([[6.0, 0.0, 1.0]]))
    assert depth[7] == pytest.approx(5.0, abs=0.01) and depth[8] == pytest.approx(5.0, abs=0.01)
    assert depth[0] == 20.0 and depth[-1] == 20.0 and radius[7] == 1.0


def test_car_is_deterministic_under_a_seed():
    def rollout(seed):
        env = CarEnv()
        obs = [env.reset(seed=seed)[0]]
        for _ in range(20):
            obs.append(env.step(np.array([0.3, 0.8], np.float32))[0])
        return np.array(obs)

    assert np.array_equal(rollout(1), rollout(1)) and not np.array_equal(rollout(1), rollout(2))


def test_depth_regression_beats_a_constant():
    depth = DepthRegression(views=150)
    assert depth.w.shape == (10,) and depth.r2 > 0.8 and depth.rmse_log < 0.35
    cues = np.column_stack([np.full(N_STRIPES, 0.4 / 5.0), np.full(N_STRIPES, 0.6 / 5.0),
                            np.full(N_STRIPES, np.exp(-5.0 / 8.0))])
    assert depth.predict(cues) == pytest.approx(np.full(N_STRIPES, 5.0), rel=0.3)  # clean cues of 5 m


def test_pegasus_forests_make_the_steering_objective_deterministic():
    depth = DepthRegression(views=60)
    scenarios = draw_scenarios(2, 2.0, np.random.default_rng(0))
    u = (HAND_WRITTEN - LOW) / (HIGH - LOW)
    first = scenario_value(u, depth, scenarios, 2.0)
    assert scenario_value(u, depth, scenarios, 2.0) == first
    assert 0.0 < first <= 10.0  # at most 2 s at 5 m/s
