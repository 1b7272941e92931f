"""The speed path of DQN: the textbook update of ``agent.py``, computed faster, same numbers.

Three tricks, each measured in docs/benchmark.md and each tested against the textbook update
(tests/test_textbook_dqn.py and tests/test_flat_params.py: equal parameters after N updates):

1. **One flat theta** (``flat_params.py``): every parameter is a view of one vector, so
   zeroing, gradient clipping and Adam's step are one tensor op each (fused Adam) instead of
   a loop over the layers' tensors -- most of a small network's update time.
2. **Clipping with the comparison in Python**: ``g <- g c / ||g||`` runs only when
   ``||g|| > c``; ``clip_grad_norm_``'s tensor ops each time cost ~80 us of a ~900 us
   CartPole update.
3. **A burst of updates with one target forward**: theta^- does not change between the
   ``gradient_steps`` updates of one learning step (it is synced by env steps), so
   Q(s', .; theta^-) of all their minibatches comes from one forward pass (the minibatches
   are drawn at once, as the textbook ``learn`` draws them).

``select_impl`` picks this class only where it is the same computation: the config's own
agent (not a subclass), and a network whose parameters can share one vector.
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
import torch
from torch import nn

from orbcatch.dqn.agent import DQNAgent, make_optimizer, td_target
from orbcatch.dqn.flat_params import flatten_parameters
from orbcatch.dqn.networks import ConvQNetwork
from orbcatch.dqn.replay import ReplayBatch
from orbcatch.errors import ConfigError

log = logging.getLogger("orbcatch")
IMPLS = ("auto", "textbook", "fast")


class FlatGradOptimizer:
    """Mixin: ``zero_grad`` zeroes the flat gradient in place instead of setting it to None --
    the layers' ``.grad`` are views of it, so a student's textbook
    ``zero_grad(); loss.backward(); step()`` on this agent still trains theta."""

    def zero_grad(self, set_to_none: bool = True) -> None:  # noqa: ARG002 (the views must stay)
        for group in self.param_groups:
            for p in group["params"]:
                p.grad.zero_()


def _flat_optimizer(theta: nn.Parameter, name: str, lr: float, adam_eps: float) -> torch.optim.Optimizer:
    base = make_optimizer([theta], name, lr, adam_eps, fused=name == "adam" and theta.device.type in ("cpu", "cuda"))
    flat = type(f"Flat{type(base).__name__}", (FlatGradOptimizer, type(base)), {})
    base.__class__ = flat
    return base


class FastDQNAgent(DQNAgent):
    """``DQNAgent`` with a flat theta, fused Adam and bursts of updates (same numbers)."""

    impl = "fast"

    def build_optimizer(self) -> torch.optim.Optimizer:
        self.theta = flatten_parameters(self.q_network)
        return _flat_optimizer(self.theta, self.optimizer_name, self.lr, self.adam_eps)

    def clip_gradient(self) -> float:
        norm = float(torch.linalg.vector_norm(self.theta.grad))
        if self.max_grad_norm and norm > self.max_grad_norm:
            self.theta.grad.mul_(self.max_grad_norm / (norm + 1e-6))
        return norm

    def update(self, batch: ReplayBatch) -> dict[str, Any]:
        return self.update_many(batch, 1)

    def learn(self, memory: Any, n_updates: int, batch_size: int, beta: float = 0.4) -> tuple[dict[str, Any], Any]:
        """As ``DQNAgent.learn``; with uniform replay the ``n_updates`` minibatches are updated as one
        burst (prioritized replay: priorities change between updates, so one at a time)."""
        if memory.tree is not None:  # prioritized replay
            return super().learn(memory, n_updates, batch_size, beta)
        batch = memory.sample(n_updates * batch_size, beta)
        return self.update_many(batch, n_updates), batch.minibatch(n_updates - 1, n_updates)

    def update_many(self, batch: ReplayBatch, n_updates: int) -> dict[str, Any]:
        """``n_updates`` gradient steps, step k on the k-th of ``n_updates`` equal slices of ``batch``."""
        dev, size = self.device, len(batch.actions) // n_updates
        obs = torch.as_tensor(batch.obs, device=dev)
        next_obs = torch.as_tensor(batch.next_obs, device=dev)
        actions = torch.as_tensor(batch.actions, device=dev).unsqueeze(1)
        rewards, dones, discounts = (torch.as_tensor(x, device=dev) for x in
                                     (batch.rewards, batch.dones, batch.discounts))
        # uniform replay: all weights are 1, so the plain mean loss (two autograd nodes fewer)
        weights = None if np.all(batch.weights == 1.0) else torch.as_tensor(batch.weights, device=dev)
        # Double DQN feeds s' to both networks: a conv pair scales the frames once (ConvQNetwork.scale)
        shared = self.double_dqn and _scales_alike(self.q_network, self.target_network)
        with torch.no_grad():
            if shared:
                next_obs = self.q_network.scale(next_obs)
                next_q_target = self.target_network.q_from_scaled(next_obs)
            else:
                next_q_target = self.target_network(next_obs)  # (n_updates * batch, n_actions)
            # DQN's targets depend on theta^- only: all of the burst's at once; Double DQN's
            # argmax uses the online theta, which changes each step: slice by slice
            targets = None if self.double_dqn else td_target(rewards, dones, discounts, next_q_target)
        online_next = self.q_network.q_from_scaled if shared else self.q_network
        obs_k, actions_k = obs.split(size), actions.split(size)  # views: the k-th minibatch
        weights_k = [None] * n_updates if weights is None else weights.split(size)
        for k in range(n_updates):
            s = slice(k * size, (k + 1) * size)
            if targets is None:  # Double DQN
                with torch.no_grad():
                    y = td_target(rewards[s], dones[s], discounts[s], next_q_target[s], online_next(next_obs[s]))
            else:
                y = targets[s]
            loss, q, grad_norm = self._gradient_step(obs_k[k], actions_k[k], y, weights_k[k])
        # the last step's figures (a NaN anywhere in the burst carries through to them)
        return {"td_loss": loss.detach(), "q_values": q.mean(), "grad_norm": grad_norm, "td_errors": y - q}

    def _gradient_step(self, obs: torch.Tensor, actions: torch.Tensor, y: torch.Tensor,
                       weights: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor, float]:
        q = self.q_network(obs).gather(1, actions).squeeze(1)  # Q(s, a; theta), (batch,)
        if weights is None:
            loss = self.loss_fn(q, y)
        else:
            loss = (weights * self.loss_fn(q, y, reduction="none")).mean()
        self.theta.grad.zero_()
        loss.backward()
        grad_norm = self.clip_gradient()
        self.optimizer.step()
        self.updates += 1
        return loss, q.detach(), grad_norm


def _scales_alike(q_network: nn.Module, target_network: nn.Module) -> bool:
    """Both networks are the same conv class, whose ``scale`` depends on the input only."""
    return type(q_network) is type(target_network) is ConvQNetwork


def select_impl(requested: str, agent_class: type[DQNAgent], q_network: nn.Module) -> type[DQNAgent]:
    """The class to build: ``agent.impl`` = textbook | fast | auto (fast where it is the same
    computation; otherwise the textbook agent, with a log line saying why)."""
    if requested not in IMPLS:
        raise ConfigError(f"agent.impl = {requested!r} is unknown; allowed: {list(IMPLS)}")
    if requested == "textbook" or issubclass(agent_class, FastDQNAgent):
        return agent_class
    params = [p for p in q_network.parameters() if p.requires_grad]
    reasons = []
    if agent_class is not DQNAgent:
        reasons.append(f"agent.agent_class = {agent_class.__module__}.{agent_class.__qualname__} may override the update")
    if len({(p.dtype, p.device) for p in params}) > 1:
        reasons.append("the network's parameters differ in dtype or device")
    if len({p.data_ptr() for p in params}) < len(params):
        reasons.append("the network shares parameters")
    if not reasons:
        return FastDQNAgent
    if requested == "fast":
        raise ConfigError(f"agent.impl = 'fast' cannot be used: {'; '.join(reasons)}; allowed: agent.impl=auto or textbook")
    log.info("DQN speed path off (the textbook update is used): %s", "; ".join(reasons))
    return agent_class
