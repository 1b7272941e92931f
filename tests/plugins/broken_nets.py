"""Networks that misbehave on purpose."""

import torch
from torch import nn


class ExplodingQNetwork(nn.Module):
    """Gives finite Q-values until its first optimiser step, then infinite ones."""

    def __init__(self, obs_shape, n_actions, dueling=False, hidden_sizes=None):
        super().__init__()
        self.linear = nn.Linear(int(torch.tensor(obs_shape).prod()), n_actions)

    def forward(self, obs):
        q = self.linear(obs.float().flatten(1))
        return q * 1e39 if self.training and self.linear.weight.grad is not None else q
