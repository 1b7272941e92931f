"""``make_env``: one env with its preprocessing, built from Gymnasium's own wrappers.

The pixel pipeline of DQN (Mnih et al. 2015), each step optional and set from config
(``conf/preprocess/``):

    RecordEpisodeStatistics -> MaxAndSkipObservation(frame_skip) -> GrayscaleObservation
    -> ResizeObservation(resize) -> FrameStackObservation(frame_stack) -> your wrappers

Gray frames are kept without a channel axis, so a stack of 4 is ``(4, 84, 84)`` uint8,
channels first as torch expects.  Observations that are not images (OrbCatch
``obs_type="state"``, CartPole) skip the image steps.  A student's own wrapper is a
``_target_`` entry in ``preprocess.wrappers``: it is applied last, to the stacked frames.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import cv2
import gymnasium as gym
import numpy as np
from gymnasium.wrappers import (
    FrameStackObservation,
    GrayscaleObservation,
    MaxAndSkipObservation,
    RecordEpisodeStatistics,
    ResizeObservation,
)

import orbcatch  # noqa: F401  (registers orbcatch/OrbCatch-v0)
from orbcatch.errors import ConfigError
from orbcatch.plugins.build import PluginError
from orbcatch.plugins.reward import CustomReward

PREPROCESS_KEYS = ("frame_skip", "grayscale", "resize", "frame_stack", "wrappers")


def is_image_space(space: gym.Space) -> bool:
    return isinstance(space, gym.spaces.Box) and space.dtype == np.uint8 and len(space.shape) in (2, 3)


def make_env(env_id: str, kwargs: Mapping[str, Any] | None = None,
             max_episode_steps: int | None = None, preprocess: Mapping[str, Any] | None = None,
             render_mode: str | None = None, reward_fn: Callable | None = None) -> gym.Env:
    """Make ``env_id`` with ``kwargs`` and wrap it with the preprocessing of ``preprocess``.

    ``reward_fn`` (``orbcatch.plugins.Transition -> float``), if given, replaces the
    reward right after the env, before frame skip and the episode statistics.

    ``preprocess`` keys: ``frame_skip`` (int, 1 = off), ``grayscale`` (bool), ``resize``
    ((h, w) or null), ``frame_stack`` (int, 1 = off), ``wrappers`` (callables taking and
    returning an env, applied last).
    """
    pre = dict(preprocess or {})
    unknown = sorted(set(pre) - set(PREPROCESS_KEYS))
    if unknown:
        raise ConfigError(f"unknown preprocess key(s) {unknown}; allowed: {list(PREPROCESS_KEYS)}")
    if env_id not in gym.registry:
        raise ConfigError(f"unknown Gymnasium env id {env_id!r}; allowed: a registered id such as "
                         "'orbcatch/OrbCatch-v0' or 'CartPole-v1'")
    extra = {"render_mode": render_mode} if render_mode else {}
    if max_episode_steps is not None:
        extra["max_episode_steps"] = int(max_episode_steps)
    env = gym.make(env_id, **dict(kwargs or {}), **extra)
    if reward_fn is not None:
        env = CustomReward(env, reward_fn)
    env = RecordEpisodeStatistics(env)
    skip = int(pre.get("frame_skip", 1))
    if skip < 1:
        raise ConfigError(f"preprocess.frame_skip = {skip}; allowed: an integer >= 1")
    if skip > 1:  # max-pooling the last two frames only makes sense for images
        env = MaxAndSkipObservation(env, skip=skip) if is_image_space(env.observation_space) \
            else ActionRepeat(env, skip)
    if is_image_space(env.observation_space):
        if pre.get("grayscale", False) and len(env.observation_space.shape) == 3:
            env = FastGrayscaleObservation(env)
        size = tuple(int(v) for v in pre.get("resize") or ())
        if size and size != env.observation_space.shape[:2]:
            env = ResizeObservation(env, size)
    stack = int(pre.get("frame_stack", 1))
    if stack < 1:
        raise ConfigError(f"preprocess.frame_stack = {stack}; allowed: an integer >= 1")
    if stack > 1:
        env = FrameStackObservation(env, stack_size=stack)
    for wrapper in _as_list(pre.get("wrappers")):
        env = _apply_wrapper(wrapper, env)
    return env


class FastGrayscaleObservation(GrayscaleObservation):
    """Gymnasium's ``GrayscaleObservation(keep_dim=False)`` computed by OpenCV.

    Gymnasium's version multiplies in float64 and sums (~230 us per 84x84 frame here, more
    than the whole physics step); ``cv2.cvtColor`` gives the same gray image (ITU-R 601
    weights instead of 709) in a few microseconds.  Same spaces, same wrapper semantics.
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env, keep_dim=False)
        self.func = lambda obs: cv2.cvtColor(obs, cv2.COLOR_RGB2GRAY)


class ActionRepeat(gym.Wrapper):
    """Frame skip for non-image observations: repeat the action ``skip`` times, sum rewards.

    (Gymnasium's ``MaxAndSkipObservation`` max-pools the last two observations, which is
    right for flickering Atari frames and wrong for a state vector.)
    """

    def __init__(self, env: gym.Env, skip: int) -> None:
        super().__init__(env)
        self.skip = skip

    def step(self, action):
        total = 0.0
        for _ in range(self.skip):
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        return obs, total, terminated, truncated, info


def _as_list(wrappers: Sequence[Callable] | Mapping[str, Callable] | None) -> list[Callable]:
    if wrappers is None:
        return []
    if isinstance(wrappers, Mapping):  # a dict keeps Hydra overrides addressable by name
        return [w for w in wrappers.values() if w is not None]
    return list(wrappers)


def _apply_wrapper(wrapper: Callable, env: gym.Env) -> gym.Env:
    name = getattr(wrapper, "__qualname__", None) or getattr(getattr(wrapper, "func", None), "__qualname__", repr(wrapper))
    out = wrapper(env)
    if not isinstance(out, gym.Env):
        raise PluginError(f"preprocess wrapper {name} returned {type(out).__name__}; "
                        "allowed: a gymnasium.Env (a wrapper takes an env and returns an env)")
    return out
