"""Plug-ins that break their interface on purpose, one way each (tests/test_extensions.py)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
from torch import nn


def reward_as_tuple(t):
    """Returns (reward, info) instead of a float."""
    return t.score, {}


def reward_nan(t):
    return float("nan")


class ResizeWithoutSpace(gym.ObservationWrapper):
    """Halves the frames but forgets to update observation_space."""

    def observation(self, obs):
        return obs[..., ::2, ::2]


def not_a_wrapper(env):
    """Returns the observation space instead of an env."""
    return env.observation_space


class WrongActionsQNetwork(nn.Module):
    """One Q-value too many."""

    def __init__(self, obs_shape, n_actions, **unused):
        super().__init__()
        self.linear = nn.Linear(int(np.prod(obs_shape)), n_actions + 1)

    def forward(self, obs):
        return self.linear(obs.float().flatten(1))


class SqueezedQNetwork(WrongActionsQNetwork):
    """Drops the batch axis for a batch of one... and the action axis: returns (batch,)."""

    def forward(self, obs):
        return self.linear(obs.float().flatten(1)).max(dim=1).values


class NumpyQNetwork(WrongActionsQNetwork):
    """Computes Q outside torch: no gradient reaches the weights."""

    def forward(self, obs):
        return torch.as_tensor(self.linear(obs.float().flatten(1))[:, :-1].detach().numpy())


class BlindQNetwork(nn.Module):
    """Ignores its input: trainable, differentiable, right shape -- and cannot fit anything."""

    def __init__(self, obs_shape, n_actions, **unused):
        super().__init__()
        self.bias = nn.Parameter(torch.zeros(n_actions))

    def forward(self, obs):
        return self.bias.expand(len(obs), -1)


def float_actions(q_values, global_step, rng):
    """argmax as floats."""
    return q_values.argmax(axis=1).astype(np.float64)


def one_action_too_many(q_values, global_step, rng):
    return np.full(len(q_values), q_values.shape[1], dtype=np.int64)


def scalar_action(q_values, global_step, rng):
    return 0
