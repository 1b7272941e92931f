"""Plug-in 3, the Q-network: ``model._target_`` built with ``(obs_shape, n_actions)`` (task 3)."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from hydra.errors import InstantiationException
from hydra.utils import instantiate

from orbcatch.plugins.build import PluginError, target_of


def build_model(node: Any, obs_shape: tuple[int, ...], n_actions: int) -> Any:
    """``instantiate(cfg.model, obs_shape=..., n_actions=...)`` with a one-line error."""
    target, keys = target_of(node), sorted(k for k in node if not str(k).startswith("_"))
    try:
        return instantiate(node, obs_shape=obs_shape, n_actions=n_actions)
    except InstantiationException as err:
        cause = err.__cause__  # the builder's own error (Hydra's message ends in "full_key: model")
        detail = f"{type(cause).__name__}: {str(cause).splitlines()[0]}" if cause else str(err).splitlines()[-1].strip()
        raise PluginError(f"model {target} could not be built with obs_shape={obs_shape}, n_actions={n_actions}"
                          f"{', ' + ', '.join(keys) if keys else ''} ({detail}); "
                          "allowed: a class or function taking these keywords (or **kwargs)") from err


def check_q_network(net: torch.nn.Module, obs: np.ndarray, n_actions: int, name: str) -> None:
    """``net(obs)`` for a batch (batch, *obs_shape) as the env gives it (uint8 pixels are not
    scaled) must be a differentiable float tensor (batch, n_actions) of finite Q-values."""
    params = [p for p in net.parameters() if p.requires_grad]
    if not params:
        raise PluginError(f"model {name} has no trainable parameters; allowed: an nn.Module with layers")
    batch, was_training = torch.as_tensor(obs, device=params[0].device), net.training
    net.eval()  # no BatchNorm statistics are touched by the check
    try:
        q = net(batch)
    except Exception as err:
        raise PluginError(f"model {name} failed on a batch of shape {tuple(batch.shape)} {batch.dtype} "
                          f"({type(err).__name__}: {str(err).splitlines()[0]}); allowed: forward(obs) with "
                          "obs (batch, *obs_shape) as the env gives it") from err
    finally:
        net.train(was_training)
    want = (len(obs), n_actions)
    if not torch.is_tensor(q):
        raise PluginError(f"model {name} returned {type(q).__name__}; allowed: a torch.Tensor {want}")
    if tuple(q.shape) != want:
        raise PluginError(f"model {name} returned shape {tuple(q.shape)} for a batch of {len(obs)} "
                          f"observations; allowed: (batch, n_actions) = {want}")
    if not q.is_floating_point():
        raise PluginError(f"model {name} returned dtype {q.dtype}; allowed: a float tensor (Q-values)")
    if not torch.isfinite(q).all():
        raise PluginError(f"model {name} returned non-finite Q-values; allowed: finite floats")
    if not q.requires_grad:
        raise PluginError(f"model {name} returned Q-values without a gradient (detached, or computed "
                          "outside torch); allowed: a differentiable function of its parameters")
