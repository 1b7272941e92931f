"""Task 3, the DQN architecture: a worked example of your own Q-network.

    python train.py model._target_=examples.student.network.TinyQNetwork
    python train.py model=mlp env.kwargs.obs_type=state preprocess=none model._target_=examples.student.network.TinyQNetwork

The class is called as ``TinyQNetwork(obs_shape=..., n_actions=..., **the model group's keys)``
and maps a batch of observations, exactly as the env gives them (uint8 pixels 0..255), to
Q(s, .; theta): a float tensor (batch, n_actions).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn


class TinyQNetwork(nn.Module):
    """One conv layer 8x8/4 (pixels) or none (vectors), then fc ``hidden`` -> n_actions."""

    def __init__(self, obs_shape: Sequence[int], n_actions: int, hidden: int = 64, channels: int = 8,
                 **unused: object) -> None:  # **unused: the model group's other keys (dueling, ...)
        super().__init__()
        self.pixels = len(obs_shape) == 3
        self.features = (nn.Sequential(nn.Conv2d(obs_shape[0], channels, 8, 4), nn.ReLU(), nn.Flatten())
                         if self.pixels else nn.Flatten())
        with torch.no_grad():
            n = self.features(torch.zeros(1, *obs_shape)).shape[1]
        self.q = nn.Sequential(nn.Linear(n, hidden), nn.ReLU(), nn.Linear(hidden, n_actions))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = obs.float() / 255.0 if self.pixels else obs.float()  # the network scales its own input
        return self.q(self.features(x))  # (batch, n_actions)
