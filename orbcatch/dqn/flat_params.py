"""A network's parameters as views of one flat vector ``theta`` (and its gradients of one flat ``grad``).

The update of a small Q-network is mostly per-tensor overhead, not arithmetic: on the CartPole
MLP (6 tensors) ``zero_grad``, the gradient-norm clipping and Adam's step each loop over the
tensors, ~60% of the optimiser's time in cProfile.  With every parameter a view into one
vector they act on a single tensor -- the same numbers (Adam is element-wise and the norm
is the norm of the concatenation), one kernel each.  The network itself is unchanged: each
``nn.Linear`` still owns a ``weight`` Parameter, it just lives inside ``theta``, and backward
accumulates into the views of ``theta.grad`` in place.  (The "contiguous parameters" trick of
apex and DeepSpeed.)
"""

from __future__ import annotations

import torch
from torch import nn

ALIGN = 16  # elements: 64 bytes of float32


def flatten_parameters(module: nn.Module) -> nn.Parameter:
    """Move the trainable parameters of ``module`` into one flat Parameter; returns it.

    After the call ``module``'s parameters are views of the returned ``theta`` and their
    ``.grad`` views of ``theta.grad`` (zeros): reset gradients with ``theta.grad.zero_()``,
    never ``set_to_none`` (that would cut the views).  Call it after ``module.to(device)``.
    """
    params = [p for p in module.parameters() if p.requires_grad]
    starts, end = [], 0
    for p in params:  # each tensor starts on a 64-byte boundary: oneDNN copies unaligned weights
        starts.append(end)
        end = -(-(end + p.numel()) // ALIGN) * ALIGN
    theta = nn.Parameter(torch.zeros(end, dtype=params[0].dtype, device=params[0].device))
    theta.grad = torch.zeros_like(theta)  # the padding's gradient stays 0, so Adam leaves it at 0
    for p, start in zip(params, starts):  # views keep the strides (a channels_last conv stays one)
        view = theta.data[start:start + p.numel()].as_strided(p.shape, p.stride())
        view.copy_(p.detach())
        p.data, p.grad = view, theta.grad[start:start + p.numel()].as_strided(p.shape, p.stride())
    return theta
