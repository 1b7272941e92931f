"""make_env: Gymnasium's wrappers assembled from the preprocess config."""

import gymnasium as gym
import numpy as np
import pytest

from orbcatch.envs.preprocessing import make_env
from orbcatch.errors import ConfigError, OrbCatchError
from orbcatch.plugins import PluginError

STANDARD = {"frame_skip": 2, "grayscale": True, "resize": [84, 84], "frame_stack": 4}


def test_standard_pixel_stack_shape_and_dtype():
    env = make_env("orbcatch/OrbCatch-v0", {"level": 1, "obs_size": [96, 96]}, preprocess=STANDARD)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (4, 84, 84) and obs.dtype == np.uint8
    assert env.observation_space.shape == (4, 84, 84)
    obs2, *_ = env.step(0)
    np.testing.assert_array_equal(obs2[:3], obs[1:])  # the stack shifts by one frame


def test_frame_skip_repeats_the_action_and_sums_rewards():
    plain = make_env("orbcatch/OrbCatch-v0", {"level": 1, "obs_type": "state",
                                              "shaping": {"step_cost": 1.0}})
    skipped = make_env("orbcatch/OrbCatch-v0", {"level": 1, "obs_type": "state",
                                                "shaping": {"step_cost": 1.0}}, preprocess={"frame_skip": 3})
    plain.reset(seed=0)
    skipped.reset(seed=0)
    for _ in range(3):
        last = plain.step(2)
    got = skipped.step(2)
    np.testing.assert_array_equal(got[0], last[0])
    assert got[1] == pytest.approx(-3.0)


def test_state_observations_skip_the_image_steps():
    env = make_env("CartPole-v1", preprocess={"grayscale": True, "resize": [84, 84]})
    assert env.observation_space.shape == (4,)
    env = make_env("orbcatch/OrbCatch-v0", {"obs_type": "state"}, max_episode_steps=5, preprocess=STANDARD)
    env.reset(seed=0)
    for t in range(10):
        *_, terminated, truncated, info = env.step(0)
        if truncated:
            break
    assert t == 2 and info["episode"]["l"] == 5  # 3 agent steps: 2 + 2 + 1 (cut by the limit)


def test_a_students_wrapper_is_applied_last():
    env = make_env("CartPole-v1", preprocess={"wrappers": [lambda e: gym.wrappers.TransformReward(e, lambda r: 2 * r)]})
    env.reset(seed=0)
    assert env.step(0)[1] == 2.0


@pytest.mark.parametrize("pre, error, match", [
    ({"frame_skipp": 2}, ConfigError, "unknown preprocess key"),
    ({"frame_skip": 0}, ConfigError, "frame_skip = 0"),
    ({"wrappers": [lambda e: 3]}, PluginError, "returned int"),
])
def test_bad_preprocess_is_refused(pre, error, match):
    with pytest.raises(error, match=match) as err:
        make_env("CartPole-v1", preprocess=pre)
    assert isinstance(err.value, OrbCatchError)  # train.py prints it as one line


def test_unknown_env_id():
    with pytest.raises(ConfigError, match="unknown Gymnasium env id 'Nope-v0'"):
        make_env("Nope-v0")
