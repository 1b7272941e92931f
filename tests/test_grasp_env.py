"""GraspEnv: Gymnasium's checker, determinism under a seed, the slide's rewards, and the physics under fuzz."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import orbcatch.grasping  # noqa: F401  (registers orbcatch/Grasp-v0)
from orbcatch.grasping.env import MISS, UNSTABLE, GraspEnv
from orbcatch.grasping.hand import SPREAD_MAX, Hand
from orbcatch.grasping.shapes import OBJECTS, object_spec, random_polygon
from orbcatch.grasping.world import Physics, simulate_grasp


@pytest.mark.parametrize("obs_type", ["grid", "state", "pixels"])
def test_passes_gymnasiums_checker(obs_type):
    env = gym.make("orbcatch/Grasp-v0", obs_type=obs_type, object="telephone", render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (84, 84, 3) and frame.dtype == np.uint8


def rollout(seed: int, actions: list[int]) -> list:
    env = GraspEnv("L", obs_type="state", object_angle=None, cache=False)
    obs, _ = env.reset(seed=seed)
    out = [obs.tolist()]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs.tolist(), r, term, sorted((k, str(v)) for k, v in info.items())))
        if term:
            break
    return out


def test_same_seed_same_episode_bit_for_bit():
    actions = [0, 2, 4, 6, 1, 8]
    first = rollout(7, actions)
    assert first == rollout(7, actions)
    assert first != rollout(8, actions)  # another seed, another start pose and object angle


def test_the_slides_rewards():
    env = GraspEnv("box", hand="parallel")
    env.reset(seed=0)
    env.pose[:] = (0, 0, 3, 0)  # closing across the short side, centred
    assert env.step(env.actions.index("grasp"))[1] == pytest.approx(0.2491, abs=2e-3)
    env.reset(seed=0)
    env.pose[:] = (3, 3, 0, 0)  # beside the box: the fingers close on nothing
    _, r, terminated, _, info = env.step(env.actions.index("grasp"))
    assert (r, terminated, info["n_contacts"]) == (MISS, True, 0)
    frictionless = GraspEnv("disc", hand="parallel", mu=0.0)
    frictionless.reset(seed=0)
    frictionless.pose[:] = (0, 0, 0, 0)  # two contacts, no friction: no force closure
    _, r, _, _, info = frictionless.step(frictionless.actions.index("grasp"))
    assert (r, info["n_contacts"]) == (UNSTABLE, 2)


def test_a_finger_on_the_object_cannot_be_placed():
    result = simulate_grasp(object_spec("bar"), (0, 0, 0), Hand("parallel"), (9.0, 0.0, 0.0))  # one finger lands at x = 0, on the bar
    assert not result.placed and result.n_contacts == 0


def test_a_grasp_off_the_centre_of_gravity_turns_the_object():
    centred = simulate_grasp(object_spec("bar"), (0, 0, 0), Hand("parallel"), (0.0, 0.0, np.pi / 2 + 0.7))
    assert abs(centred.rotation) > 0.2  # 0.7 rad > atan(mu) = 0.46: the contacts slip and the bar turns


def test_spread_moves_the_two_fingers_apart():
    hand = Hand("barrett")
    closed = np.array([p for p, _ in hand.rails(0.0)])
    open_ = np.array([p for p, _ in hand.rails(SPREAD_MAX)])
    assert np.linalg.norm(closed[1] - closed[2]) == pytest.approx(hand.finger_gap)
    assert np.linalg.norm(open_[1] - open_[2]) == pytest.approx(2 * hand.opening * np.sin(np.pi / 3))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), kind=st.sampled_from(["parallel", "barrett"]),
       name=st.sampled_from([*OBJECTS, "random"]), x=st.floats(-6, 6), y=st.floats(-6, 6),
       theta=st.floats(-np.pi, np.pi), spread=st.floats(0, SPREAD_MAX), mu=st.floats(0.0, 1.5))
def test_fuzz_no_nan_no_explosion(seed, kind, name, x, y, theta, spread, mu):
    spec = random_polygon(np.random.default_rng(seed)) if name == "random" else object_spec(name)
    r = simulate_grasp(spec, (0.0, 0.0, float(seed % 7)), Hand(kind), (x, y, theta), spread, Physics(mu=mu))
    values = [r.quality, r.shift, r.rotation, r.net_force, r.lift_torque]
    assert np.all(np.isfinite(values)) and np.all(np.isfinite(r.points)) and np.all(np.isfinite(r.normals))
    assert 0.0 <= r.quality < 2.0 and r.shift < 20.0 and abs(r.rotation) < 2 * np.pi  # fingers travel < 10 cm
    assert r.n_contacts == len(r.points) <= 2 * Hand(kind).n_fingers


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 1000), actions=st.lists(st.integers(0, 8), min_size=1, max_size=25))
def test_fuzz_random_actions_stay_in_the_spaces(seed, actions):
    env = GraspEnv("mug", obs_type="state", object_angle=None)
    obs, _ = env.reset(seed=seed)
    for a in actions:
        obs, r, term, _, _ = env.step(a)
        assert env.observation_space.contains(obs) and np.isfinite(r)
        if term:
            break
