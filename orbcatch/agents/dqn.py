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
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from orbcatch.agents.flat_params import flatten_parameters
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


def epsilon_greedy(greedy: Callable[[], np.ndarray], n: int, n_actions: int, epsilon: float,
                   rng: np.random.Generator) -> np.ndarray:
    """For each of ``n`` envs: a uniform random action with probability epsilon, else the
    greedy ``argmax_a Q(s, a)`` from ``greedy()`` -- called only if some env exploits, so a
    fully random step (epsilon = 1 at the start) costs no forward pass, and a greedy one
    (epsilon = 0, evaluation) draws nothing from ``rng``."""
    if epsilon <= 0.0:
        return greedy()
    explore = rng.random(n) < epsilon
    if explore.all():
        return rng.integers(0, n_actions, n)
    actions = greedy()
    if explore.any():
        actions[explore] = rng.integers(0, n_actions, int(explore.sum()))
    return actions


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
        self._sync_pairs = list(zip([*self.target_network.parameters(), *self.target_network.buffers()],
                                    [*self.q_network.parameters(), *self.q_network.buffers()]))
        self.n_actions, self.gamma = n_actions, gamma
        self.loss_fn = F.smooth_l1_loss if loss == "huber" else F.mse_loss
        self.max_grad_norm, self.double_dqn, self.tau = max_grad_norm, double_dqn, tau
        # theta as one flat vector (agents/flat_params.py), and fused Adam on it: zeroing, clipping
        # and the optimiser step are one tensor op each instead of a loop over the layers' tensors
        self.theta = flatten_parameters(self.q_network)
        self.optimizer = (torch.optim.Adam([self.theta], lr=lr, eps=adam_eps, fused=True) if optimizer == "adam"
                          else torch.optim.RMSprop([self.theta], lr=lr, alpha=0.95, eps=0.01, centered=True))
        self.rng = np.random.default_rng(seed)
        self.updates = 0

    # --- acting -------------------------------------------------------------------------
    @torch.inference_mode()  # no autograd bookkeeping at all (no_grad keeps some): ~4% of a pixel act
    def q_values(self, obs: np.ndarray) -> np.ndarray:
        """Q(s, .; theta) for a batch of observations: (batch, n_actions)."""
        return self.q_network(torch.as_tensor(obs, device=self.device)).cpu().numpy()

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        """epsilon-greedy: a random action with probability epsilon, else argmax_a Q(s, a).

        ``rng``: the evaluation's own generator, so that evaluating leaves training's draws alone."""
        return epsilon_greedy(lambda: self.q_values(obs).argmax(axis=1), len(obs), self.n_actions, epsilon,
                              self.rng if rng is None else rng)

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
        rewards, dones, discounts = (torch.as_tensor(x, device=dev) for x in
                                     (batch.rewards, batch.dones, batch.discounts))
        # uniform replay: all weights are 1, so the plain mean loss (two autograd nodes fewer)
        weights = None if np.all(batch.weights == 1.0) else torch.as_tensor(batch.weights, device=dev)
        with torch.no_grad():
            next_q_target = self.target_network(next_obs)  # (n_updates * batch, n_actions)
            # DQN's targets depend on theta^- only: all of the burst's at once; Double DQN's
            # argmax uses the online theta, which changes each step: slice by slice
            targets = None if self.double_dqn else td_target(rewards, dones, discounts, next_q_target)
        obs_k, actions_k = obs.split(size), actions.split(size)  # views: the k-th minibatch
        targets_k = None if targets is None else targets.split(size)
        weights_k = [None] * n_updates if weights is None else weights.split(size)
        for k in range(n_updates):
            if targets_k is None:  # Double DQN
                s = slice(k * size, (k + 1) * size)
                with torch.no_grad():
                    y = td_target(rewards[s], dones[s], discounts[s], next_q_target[s], self.q_network(next_obs[s]))
            else:
                y = targets_k[k]
            loss, q, grad_norm = self._gradient_step(obs_k[k], actions_k[k], y, weights_k[k])
        # the last step's figures (a NaN anywhere in the burst carries through to them)
        return {"td_loss": loss.detach(), "q_values": q.mean(), "grad_norm": grad_norm, "td_errors": y - q}

    def _gradient_step(self, obs: torch.Tensor, actions: torch.Tensor, y: torch.Tensor,
                       weights: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor, float]:
        """One step on L(theta); returns the loss, Q(s, a; theta) (detached) and ||grad L||."""
        q = self.q_network(obs).gather(1, actions).squeeze(1)  # Q(s, a; theta), (batch,)
        if weights is None:
            loss = self.loss_fn(q, y)
        else:  # prioritized replay: importance weights w_i scale each sample's loss
            loss = (weights * self.loss_fn(q, y, reduction="none")).mean()
        self.theta.grad.zero_()  # not zero_grad(set_to_none=True): the layers' .grad are views of it
        loss.backward()
        grad_norm = self._clip_gradient()
        self.optimizer.step()
        self.updates += 1
        return loss, q.detach(), grad_norm

    @torch.no_grad()
    def _clip_gradient(self) -> float:
        """g <- g min(1, c / ||g||) with c = max_grad_norm (Pascanu et al. 2013); returns ||g||.

        ``clip_grad_norm_``'s formula on the one flat gradient, with the comparison in Python:
        the scaling runs only when ||g|| > c (the library's tensor ops each time cost ~80 us of
        a ~900 us CartPole update)."""
        norm = float(torch.linalg.vector_norm(self.theta.grad))
        if self.max_grad_norm and norm > self.max_grad_norm:
            self.theta.grad.mul_(self.max_grad_norm / (norm + 1e-6))
        return norm

    @torch.no_grad()
    def sync_target(self, tau: float | None = None) -> None:
        """theta^- <- tau theta + (1 - tau) theta^-  (tau = 1: the hard copy of the slide)."""
        tau = self.tau if tau is None else tau
        for target, online in self._sync_pairs:  # tensor by tensor: load_state_dict costs ~10x more
            if tau >= 1.0 or not target.is_floating_point():
                target.copy_(online)
            else:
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

