"""Q-networks: ``Q(s, .; theta)``, one output per action.

* ``nature_cnn`` -- Mnih et al. 2015 (Nature): conv 32x8x8/4, 64x4x4/2, 64x3x3/1, fc 512;
* ``small_cnn`` -- Mnih et al. 2013 (NIPS workshop): conv 16x8x8/4, 32x4x4/2, fc 256;
* ``se_small_cnn`` -- small_cnn with a squeeze-and-excitation gate (Hu et al. 2018) after each
  conv layer: every channel scaled by a function of the whole frame's pooled features;
* ``relational_small_cnn`` -- small_cnn with a relational block (Zambaldi et al. 2019) after its
  conv layers: every position attends to every other (multi-head dot-product attention), then a
  position-wise MLP;
* ``mlp`` -- fully connected, for state vectors (OrbCatch ``obs_type="state"``, CartPole).

Each takes a ``dueling`` flag (Wang et al. 2016): ``Q(s, a) = V(s) + A(s, a) - mean_a A(s, a)``.
Image inputs are uint8 ``(batch, C, H, W)``; they are divided by 255 inside the network,
so the replay memory keeps bytes.  An image of shape ``(H, W, C)`` or ``(H, W)`` is
permuted/unsqueezed to channels-first here as well.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn
from torch.nn import functional as F


def linear(layer: nn.Linear, x: torch.Tensor) -> torch.Tensor:
    """``layer(x)`` without ``nn.Module.__call__``: x W^T + b.

    The module call's hook bookkeeping costs ~12 us per layer on a small CPU; on CartPole's
    MLP that was 40% of choosing an action (and of every forward pass of the update)."""
    return F.linear(x, layer.weight, layer.bias)


class QHead(nn.Module):
    """Features -> Q-values: a linear layer, or the dueling streams V and A."""

    def __init__(self, in_features: int, hidden: int, n_actions: int, dueling: bool) -> None:
        super().__init__()
        self.dueling = dueling
        if dueling:
            self.value = nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(), nn.Linear(hidden, 1))
            self.advantage = nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(), nn.Linear(hidden, n_actions))
        else:
            self.fc, self.out = nn.Linear(in_features, hidden), nn.Linear(hidden, n_actions)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        if not self.dueling:
            return linear(self.out, torch.relu(linear(self.fc, features)))  # (batch, n_actions)
        advantage = self.advantage(features)
        return self.value(features) + advantage - advantage.mean(dim=1, keepdim=True)


def _channels_first(obs_shape: Sequence[int]) -> tuple[tuple[int, int, int], bool, bool]:
    """(C, H, W), whether to permute HWC input, whether to add a channel axis."""
    if len(obs_shape) == 2:
        return (1, *obs_shape), False, True
    c, h, w = obs_shape
    if c > 4 and w <= 4:  # (H, W, C) image
        return (w, c, h), True, False
    return (c, h, w), False, False


class SqueezeExcite(nn.Module):
    """Hu et al. 2018, eq. (2)-(4): ``x_c * sigmoid(W2 relu(W1 z))_c`` with ``z_c = mean_hw x_c``.

    The gate of each channel is a function of the *whole* frame, so a feature at one place can be
    switched by what is seen at another: on level 4 "a bright orb here" turned up or down by the
    band's colour at the top of the frame, the product a plain conv torso can only form in its
    fully connected layer, from every position's features separately."""

    def __init__(self, channels: int, reduction: int = 4) -> None:
        super().__init__()
        hidden = max(4, channels // reduction)
        self.squeeze, self.excite = nn.Linear(channels, hidden), nn.Linear(hidden, channels)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        z = x.mean(dim=(2, 3))                                                   # (batch, C), eq. (2)
        gate = torch.sigmoid(linear(self.excite, torch.relu(linear(self.squeeze, z))))  # eq. (3)
        return x * gate[:, :, None, None]                                        # eq. (4)


class RelationalBlock(nn.Module):
    """Zambaldi et al. 2019, sec. 2.2: the conv map's positions as entities, each with its (x, y).

    ``e_i = W [f_i, x_i, y_i]``; one multi-head dot-product attention step,
    ``e_i <- e_i + sum_j softmax_j(q_i . k_j / sqrt(d)) v_j`` (each head on its share of ``d``),
    then ``e_i <- e_i + MLP(e_i)``, each after a layer norm; the map keeps its shape (d channels),
    so the Q head reads every position as before.  Unlike a conv layer or SE's mean, an orb's
    position can fetch what is at one chosen place far away (level 4: the band) by content, and
    the MLP combines it with the orb's own features at that position."""

    def __init__(self, channels: int, dim: int = 64, heads: int = 2) -> None:
        super().__init__()
        self.embed = nn.Linear(channels + 2, dim)
        self.norm1, self.norm2 = nn.LayerNorm(dim), nn.LayerNorm(dim)
        self.attention = nn.MultiheadAttention(dim, heads, batch_first=True)
        self.mlp = nn.Sequential(nn.Linear(dim, dim), nn.ReLU(), nn.Linear(dim, dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        b, _, h, w = x.shape
        ys, xs = torch.meshgrid(torch.linspace(-1, 1, h), torch.linspace(-1, 1, w), indexing="ij")
        coords = torch.stack([xs, ys]).to(x).expand(b, 2, h, w)
        e = self.embed(torch.cat([x, coords], dim=1).flatten(2).transpose(1, 2))  # (batch, h w, d)
        a = self.norm1(e)
        e = e + self.attention(a, a, a, need_weights=False)[0]
        e = e + self.mlp(self.norm2(e))
        return e.transpose(1, 2).reshape(b, -1, h, w)


class ConvQNetwork(nn.Module):
    """Conv torso + Q head; ``layers`` are (out_channels, kernel, stride) triples;
    ``se_reduction > 0`` puts a ``SqueezeExcite`` gate after every conv layer, ``relational_heads
    > 0`` a ``RelationalBlock`` after the last."""

    def __init__(self, obs_shape: Sequence[int], n_actions: int, layers: Sequence[Sequence[int]],
                 hidden: int, dueling: bool = False, se_reduction: int = 0, relational_heads: int = 0,
                 relational_dim: int = 64) -> None:
        super().__init__()
        (c, h, w), self.permute, self.unsqueeze = _channels_first(obs_shape)
        convs, in_ch = [], c
        for out_ch, kernel, stride in layers:
            convs += [nn.Conv2d(in_ch, out_ch, kernel, stride), nn.ReLU()]
            if se_reduction:
                convs.append(SqueezeExcite(out_ch, se_reduction))
            in_ch = out_ch
        if relational_heads:
            convs.append(RelationalBlock(in_ch, relational_dim, relational_heads))
        self.torso = nn.Sequential(*convs, nn.Flatten())
        with torch.no_grad():
            n_features = self.torso(torch.zeros(1, c, h, w)).shape[1]
        self.head = QHead(n_features, hidden, n_actions, dueling)
        # channels_last (NHWC): oneDNN's preferred layout on CPU; forward+backward of small_cnn
        # on a batch of 32 64x64x4 stacks took 9.5 ms instead of 13.8 ms (the same numbers)
        self.to(memory_format=torch.channels_last)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.q_from_scaled(self.scale(obs))  # (batch, n_actions)

    def scale(self, obs: torch.Tensor) -> torch.Tensor:
        """uint8 frames -> float in [0, 1], (batch, C, H, W) channels_last."""
        # one float copy scaled in place (x / 255 as x * (1/255)): 0.3 ms less per small_cnn
        # update than float() then / 255 (two passes, two tensors).  Reordering the bytes
        # before converting them was measured slower (2.0 against 1.7 ms for a batch of 32).
        x = obs.to(torch.float32, copy=True).mul_(1.0 / 255.0)
        if self.unsqueeze:
            x = x.unsqueeze(1)
        elif self.permute:
            x = x.permute(0, 3, 1, 2)
        return x.contiguous(memory_format=torch.channels_last)

    def q_from_scaled(self, x: torch.Tensor) -> torch.Tensor:
        """Q(s, .) of frames already through ``scale`` (Double DQN's s' is scaled once for both nets)."""
        return self.head(self.torso(x))


def nature_cnn(obs_shape: Sequence[int], n_actions: int, dueling: bool = False, hidden: int = 512) -> nn.Module:
    """Mnih et al. 2015: the DQN of the Nature paper."""
    return ConvQNetwork(obs_shape, n_actions, [(32, 8, 4), (64, 4, 2), (64, 3, 1)], hidden, dueling)


def small_cnn(obs_shape: Sequence[int], n_actions: int, dueling: bool = False, hidden: int = 256) -> nn.Module:
    """Mnih et al. 2013: the first DQN (two conv layers), 4x cheaper than nature_cnn."""
    return ConvQNetwork(obs_shape, n_actions, [(16, 8, 4), (32, 4, 2)], hidden, dueling)


def _require_count(key: str, value: object) -> None:
    """``model.<key>`` is an integer >= 1, else one line naming it."""
    if not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
        raise ValueError(f"model.{key} = {value!r}; allowed: an integer >= 1")


def se_small_cnn(obs_shape: Sequence[int], n_actions: int, dueling: bool = False, hidden: int = 256,
                 reduction: int = 4) -> nn.Module:
    """small_cnn with a squeeze-and-excitation gate after each conv layer (Hu et al. 2018)."""
    _require_count("reduction", reduction)
    return ConvQNetwork(obs_shape, n_actions, [(16, 8, 4), (32, 4, 2)], hidden, dueling, se_reduction=reduction)


def relational_small_cnn(obs_shape: Sequence[int], n_actions: int, dueling: bool = False, hidden: int = 256,
                         heads: int = 2, dim: int = 64) -> nn.Module:
    """small_cnn with a relational block after its conv layers (Zambaldi et al. 2019): 2 heads
    over 64-dim entities cost about 3x small_cnn's update on one CPU thread, 32 dims about 2x."""
    _require_count("dim", dim)
    _require_count("heads", heads)
    if dim % heads:
        raise ValueError(f"model.heads = {heads} does not divide model.dim = {dim}; allowed: a divisor of model.dim")
    return ConvQNetwork(obs_shape, n_actions, [(16, 8, 4), (32, 4, 2)], hidden, dueling,
                        relational_heads=heads, relational_dim=dim)


class MLPQNetwork(nn.Module):
    """Fully connected Q-network for vector observations."""

    def __init__(self, obs_shape: Sequence[int], n_actions: int, hidden_sizes: Sequence[int] = (120, 84),
                 dueling: bool = False) -> None:
        super().__init__()
        sizes = [int(torch.tensor(obs_shape).prod())] + list(hidden_sizes[:-1])
        self.hidden = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes, sizes[1:]))
        self.head = QHead(sizes[-1], hidden_sizes[-1], n_actions, dueling)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = obs.flatten(1).float()
        for layer in self.hidden:
            x = torch.relu(linear(layer, x))
        return self.head(x)  # (batch, n_actions)


def mlp(obs_shape: Sequence[int], n_actions: int, hidden_sizes: Sequence[int] = (120, 84),
        dueling: bool = False) -> nn.Module:
    return MLPQNetwork(obs_shape, n_actions, tuple(hidden_sizes), dueling)
