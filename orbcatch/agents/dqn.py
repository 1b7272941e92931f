"""Deep Q-learning (Mnih et al. 2015), written to be read next to the slide.

The slide's loss, with the target network theta^- "kept fixed" between syncs:

    L(theta) = E_{(s, a, r, s') ~ H} [ (r + gamma max_a' Q(s', a'; theta^-) - Q(s, a; theta))^2 ]

Options: Huber loss (the clipped error of the Nature paper) or MSE; Double DQN (van Hasselt
et al. 2016) picks ``a'`` with the online network and evaluates it with the target network;
n-step returns come from the replay memory as ``(G, gamma^m)``; prioritized replay's
importance weights scale each sample's loss.  ``terminated`` cuts the bootstrap,
``truncated`` does not (the replay memory stores ``dones`` = terminated only).
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from orbcatch.replay import ReplayBatch

LOSSES = ("huber", "mse")
OPTIMIZERS = ("adam", "rmsprop")


def td_target(rewards: torch.Tensor, dones: torch.Tensor, discounts: torch.Tensor,
              next_q_target: torch.Tensor, next_q_online: torch.Tensor | None = None) -> torch.Tensor:
    """y = G + gamma^m (1 - done) Q(s', a*; theta^-), all (batch,).

    ``a* = argmax_a Q(s', a; theta^-)`` (DQN), or ``argmax_a Q(s', a; theta)`` when
    ``next_q_online`` is given (Double DQN).  ``next_q_*`` are (batch, n_actions).
    """
    if next_q_online is None:
        bootstrap = next_q_target.max(dim=1).values
    else:
        best = next_q_online.argmax(dim=1, keepdim=True)
        bootstrap = next_q_target.gather(1, best).squeeze(1)
    return rewards + discounts * (1.0 - dones) * bootstrap


class DQNAgent:
    """Online network theta, target network theta^-, optimiser; act / update / sync_target."""

    def __init__(self, q_network: nn.Module, n_actions: int, *, lr: float = 1e-4, gamma: float = 0.99,
                 loss: str = "huber", optimizer: str = "adam", max_grad_norm: float | None = 10.0,
                 double_dqn: bool = False, tau: float = 1.0, adam_eps: float = 1.5e-4,
                 device: str | torch.device = "cpu", seed: int = 0) -> None:
        if loss not in LOSSES:
            raise ValueError(f"unknown agent.loss {loss!r}; allowed: {list(LOSSES)}")
        if optimizer not in OPTIMIZERS:
            raise ValueError(f"unknown agent.optimizer {optimizer!r}; allowed: {list(OPTIMIZERS)}")
        self.device = torch.device(device)
        self.q_network = q_network.to(self.device)
        self.target_network = copy.deepcopy(q_network).to(self.device)
        self.target_network.requires_grad_(False)
        self.n_actions, self.gamma, self.loss_name = n_actions, gamma, loss
        self.max_grad_norm, self.double_dqn, self.tau = max_grad_norm, double_dqn, tau
        params = self.q_network.parameters()
        # fused Adam: one kernel for all parameters instead of ~8 tensor ops per parameter
        # (the per-parameter loop was ~20% of a CartPole update, cProfile of the loop)
        self.optimizer = (torch.optim.Adam(params, lr=lr, eps=adam_eps, fused=True) if optimizer == "adam"
                          else torch.optim.RMSprop(params, lr=lr, alpha=0.95, eps=0.01, centered=True))
        self.rng = np.random.default_rng(seed)
        self.updates = 0

    # --- acting -------------------------------------------------------------------------
    @torch.no_grad()
    def q_values(self, obs: np.ndarray) -> np.ndarray:
        """Q(s, .; theta) for a batch of observations: (batch, n_actions)."""
        return self.q_network(torch.as_tensor(obs, device=self.device)).cpu().numpy()

    def act(self, obs: np.ndarray, epsilon: float) -> np.ndarray:
        """epsilon-greedy: a random action with probability epsilon, else argmax_a Q(s, a)."""
        n = len(obs)
        explore = self.rng.random(n) < epsilon
        actions = self.rng.integers(0, self.n_actions, n)
        if not explore.all():
            actions = np.where(explore, actions, self.q_values(obs).argmax(axis=1))
        return actions

    # --- learning -----------------------------------------------------------------------
    def update(self, batch: ReplayBatch) -> dict[str, Any]:
        """One gradient step on the TD loss; returns the figures to log (and the TD errors)."""
        return self.update_many(batch, 1)

    def update_many(self, batch: ReplayBatch, n_updates: int) -> dict[str, Any]:
        """``n_updates`` gradient steps, step k on the k-th of ``n_updates`` equal slices of ``batch``.

        The same as ``n_updates`` calls of ``update`` on the slices: theta^- does not change
        between them (it is synced by env steps), so Q(s', .; theta^-) of all slices comes from
        one forward pass -- the burst of ``gradient_steps`` updates of the zoo's CartPole
        settings then costs one target forward instead of 128.  Returns the last step's figures.
        """
        dev, size = self.device, len(batch.actions) // n_updates
        obs = torch.as_tensor(batch.obs, device=dev)
        next_obs = torch.as_tensor(batch.next_obs, device=dev)
        actions = torch.as_tensor(batch.actions, device=dev).unsqueeze(1)
        rewards, dones, discounts, weights = (torch.as_tensor(x, device=dev) for x in
                                              (batch.rewards, batch.dones, batch.discounts, batch.weights))
        with torch.no_grad():
            next_q_target = self.target_network(next_obs)  # (n_updates * batch, n_actions)
        out: dict[str, Any] = {}
        for k in range(n_updates):
            s = slice(k * size, (k + 1) * size)
            with torch.no_grad():
                next_q_online = self.q_network(next_obs[s]) if self.double_dqn else None
                y = td_target(rewards[s], dones[s], discounts[s], next_q_target[s], next_q_online)
            out = self._gradient_step(obs[s], actions[s], y, weights[s])
            if not torch.isfinite(out["td_loss"]):
                break  # the caller stops the run
        return out

    def _gradient_step(self, obs: torch.Tensor, actions: torch.Tensor, y: torch.Tensor,
                       weights: torch.Tensor) -> dict[str, Any]:
        q = self.q_network(obs).gather(1, actions).squeeze(1)  # Q(s, a; theta), (batch,)
        td_error = y - q
        per_sample = (F.smooth_l1_loss(q, y, reduction="none") if self.loss_name == "huber"
                      else F.mse_loss(q, y, reduction="none"))
        loss = (weights * per_sample).mean()
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        grad_norm = (nn.utils.clip_grad_norm_(self.q_network.parameters(), self.max_grad_norm)
                     if self.max_grad_norm else _grad_norm(self.q_network))
        self.optimizer.step()
        self.updates += 1
        return {"td_loss": loss.detach(), "q_values": q.detach().mean(), "grad_norm": grad_norm.detach(),
                "td_errors": td_error.detach()}

    @torch.no_grad()
    def sync_target(self, tau: float | None = None) -> None:
        """theta^- <- tau theta + (1 - tau) theta^-  (tau = 1: the hard copy of the slide)."""
        tau = self.tau if tau is None else tau
        if tau >= 1.0:
            self.target_network.load_state_dict(self.q_network.state_dict())
            return
        for target, online in zip(self.target_network.parameters(), self.q_network.parameters()):
            target.lerp_(online, tau)

    def target_lag(self) -> float:
        """||theta - theta^-||_2: 0 right after a hard sync, growing between syncs."""
        with torch.no_grad():
            return float(sum(((a - b) ** 2).sum() for a, b in
                             zip(self.q_network.parameters(), self.target_network.parameters())) ** 0.5)

    # --- checkpointing ------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        return {"q_network": self.q_network.state_dict(), "target_network": self.target_network.state_dict(),
                "optimizer": self.optimizer.state_dict(), "rng": self.rng.bit_generator.state,
                "updates": self.updates}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.q_network.load_state_dict(state["q_network"])
        self.target_network.load_state_dict(state["target_network"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.rng.bit_generator.state = state["rng"]
        self.updates = int(state["updates"])


def _grad_norm(module: nn.Module) -> torch.Tensor:
    grads = [p.grad.norm() for p in module.parameters() if p.grad is not None]
    return torch.stack(grads).norm() if grads else torch.zeros(())
