"""Task 2, preprocessing: a worked example of your own Gymnasium wrapper.

    python train.py preprocess.wrappers.student._target_=examples.student.wrapper.MotionChannel

Wrappers in ``preprocess.wrappers`` get the env *after* the standard steps (frame skip, gray,
resize, stack) and must return an env whose observations match its ``observation_space``.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np


class MotionChannel(gym.ObservationWrapper):
    """Adds |f_t - f_{t-1}| of the last two frames as one more channel: (C, H, W) -> (C + 1, H, W).

    Motion is what a single frame lacks (why DQN stacks frames, Mnih et al. 2015); the
    difference image makes the orb's movement explicit for a small network.
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        space = env.observation_space
        if len(space.shape) != 3 or space.shape[0] < 2 or space.dtype != np.uint8:
            raise ValueError(f"MotionChannel needs stacked uint8 frames (C >= 2, H, W), got {space.shape} "
                             f"{space.dtype}; allowed: preprocess.frame_stack >= 2 on a pixel env")
        c, h, w = space.shape
        self.observation_space = gym.spaces.Box(0, 255, (c + 1, h, w), np.uint8)

    def observation(self, obs: np.ndarray) -> np.ndarray:
        motion = np.abs(obs[-1].astype(np.int16) - obs[-2].astype(np.int16)).astype(np.uint8)
        return np.concatenate([obs, motion[None]], axis=0)  # (C + 1, H, W)
