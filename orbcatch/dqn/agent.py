"""Deep Q-learning (Mnih et al. 2015), the textbook form: read it next to the slide.

The slide's loss, with the target network theta^- "kept fixed" between syncs:

    y      = r + gamma max_a' Q(s', a'; theta^-)                     (td_target)
    L(theta) = E_{(s, a, r, s') ~ D} [ (y - Q(s, a; theta))^2 ]        (loss)

and one update is the four lines every torch program has: ``optimizer.zero_grad()``,
``loss.backward()``, clip the gradient, ``optimizer.step()`` -- with a ``torch.optim``
optimizer over ``q_network.parameters()``.

Options: Huber loss (the clipped error of the Nature paper) or MSE; Double DQN (van Hasselt
et al. 2016) picks ``a'`` with the online network and evaluates it with the target network;
n-step returns come from the replay memory as ``(G, gamma^m)``; prioritized replay's
importance weights scale each sample's loss.  ``terminated`` cuts the bootstrap,
``truncated`` does not (the replay memory stores ``dones`` = terminated only).

A subclass may override ``td_target``, ``loss`` or ``update``; ``orbcatch/dqn/fast.py`` is the
same agent with a faster update (same numbers, tested), used only when nothing is overridden.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from orbcatch.dqn.replay import ReplayBatch
from orbcatch.errors import ConfigError
from orbcatch.plugins import epsilon_greedy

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


def make_optimizer(params: Iterable[nn.Parameter], name: str, lr: float, adam_eps: float,
                   fused: bool = False) -> torch.optim.Optimizer:
    """Adam (Kingma & Ba 2015) or the Nature paper's centred RMSprop."""
    if name not in OPTIMIZERS:
        raise ConfigError(f"unknown agent.optimizer {name!r}; allowed: {list(OPTIMIZERS)}")
    if name == "adam":
        return torch.optim.Adam(params, lr=lr, eps=adam_eps, **({"fused": True} if fused else {}))
    return torch.optim.RMSprop(params, lr=lr, alpha=0.95, eps=0.01, centered=True)


class DQNAgent:
    """Online network theta, target network theta^-, optimiser; act / update / sync_target."""

    def __init__(self, q_network: nn.Module, n_actions: int, *, lr: float = 1e-4, gamma: float = 0.99,
                 loss: str = "huber", optimizer: str = "adam", max_grad_norm: float | None = 10.0,
                 double_dqn: bool = False, tau: float = 1.0, adam_eps: float = 1.5e-4,
                 device: str | torch.device = "cpu", seed: int = 0) -> None:
        if loss not in LOSSES:
            raise ConfigError(f"unknown agent.loss {loss!r}; allowed: {list(LOSSES)}")
        self.device = torch.device(device)
        self.q_network = q_network.to(self.device)                      # theta
        self.target_network = copy.deepcopy(q_network).to(self.device)  # theta^-
        self.target_network.requires_grad_(False)
        self.sync_pairs = list(zip([*self.target_network.parameters(), *self.target_network.buffers()],
                                   [*self.q_network.parameters(), *self.q_network.buffers()], strict=True))
        self.n_actions, self.gamma = n_actions, gamma
        self.loss_fn = F.smooth_l1_loss if loss == "huber" else F.mse_loss
        self.max_grad_norm, self.double_dqn, self.tau = max_grad_norm, double_dqn, tau
        self.lr, self.optimizer_name, self.adam_eps = lr, optimizer, adam_eps
        self.optimizer = self.build_optimizer()
        self.rng = np.random.default_rng(seed)
        self.updates = 0

    def learned_parameters(self) -> list[nn.Parameter]:
        """What the optimiser updates and the clipping covers: theta (a subclass may add its own)."""
        return list(self.q_network.parameters())

    def build_optimizer(self) -> torch.optim.Optimizer:
        return make_optimizer(self.learned_parameters(), self.optimizer_name, self.lr, self.adam_eps)

    # --- acting -------------------------------------------------------------------------
    @torch.inference_mode()  # no autograd bookkeeping at all while acting
    def q_values(self, obs: np.ndarray) -> np.ndarray:
        """Q(s, .; theta) for a batch of observations: (batch, n_actions)."""
        return self.q_network(torch.as_tensor(obs, device=self.device)).cpu().numpy()

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        """epsilon-greedy: a random action with probability epsilon, else argmax_a Q(s, a).

        ``rng``: the evaluation's own generator, so that evaluating leaves training's draws alone."""
        return epsilon_greedy(lambda: self.q_values(obs).argmax(axis=1), len(obs), self.n_actions, epsilon,
                              self.rng if rng is None else rng)

    # --- learning: the slide's update -----------------------------------------------------
    def tensors(self, batch: ReplayBatch) -> dict[str, torch.Tensor]:
        """The replay sample as tensors on the agent's device."""
        return {key: torch.as_tensor(getattr(batch, key), device=self.device)
                for key in ("obs", "actions", "rewards", "next_obs", "dones", "discounts", "weights")}

    @torch.no_grad()
    def td_target(self, b: dict[str, torch.Tensor]) -> torch.Tensor:
        """y = r + gamma^m (1 - done) max_a' Q(s', a'; theta^-)  (or Double DQN's), (batch,)."""
        next_q_target = self.target_network(b["next_obs"])  # (batch, n_actions)
        next_q_online = self.q_network(b["next_obs"]) if self.double_dqn else None
        return td_target(b["rewards"], b["dones"], b["discounts"], next_q_target, next_q_online)

    def loss(self, q: torch.Tensor, y: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
        """mean_i w_i l(y_i - Q(s_i, a_i; theta)), l the Huber or squared error (w = 1 unless PER)."""
        return (weights * self.loss_fn(q, y, reduction="none")).mean()

    def update(self, batch: ReplayBatch) -> dict[str, Any]:
        """One gradient step on L(theta); returns the figures to log (and the TD errors)."""
        b = self.tensors(batch)
        y = self.td_target(b)                                                # (batch,)
        q = self.q_network(b["obs"]).gather(1, b["actions"].unsqueeze(1)).squeeze(1)  # Q(s, a; theta)
        loss = self.loss(q, y, b["weights"])
        self.optimizer.zero_grad()
        loss.backward()
        grad_norm = self.clip_gradient()
        self.optimizer.step()
        self.updates += 1
        return {"td_loss": loss.detach(), "q_values": q.detach().mean(), "grad_norm": grad_norm,
                "td_errors": (y - q).detach()}

    def clip_gradient(self) -> float:
        """g <- g min(1, c / ||g||), c = max_grad_norm (Pascanu et al. 2013); returns ||g||."""
        params = [p for p in self.learned_parameters() if p.grad is not None]
        if not self.max_grad_norm:
            return float(torch.linalg.vector_norm(torch.stack([p.grad.norm() for p in params]))) if params else 0.0
        return float(nn.utils.clip_grad_norm_(params, self.max_grad_norm))

    def learn(self, memory: Any, n_updates: int, batch_size: int, beta: float = 0.4) -> tuple[dict[str, Any], Any]:
        """``n_updates`` updates, each on its own minibatch from the replay memory D; returns the
        last update's figures and its minibatch (for the debug logger).

        Uniform replay draws the step's minibatches at once (``n_updates * batch_size`` transitions
        with replacement: the same distribution as ``n_updates`` draws); prioritized replay draws
        them one at a time, because each update changes the priorities of what it sampled."""
        uniform = memory.tree is None
        minibatches = memory.sample(n_updates * batch_size, beta).split(n_updates) if uniform else None
        for k in range(n_updates):
            batch = minibatches[k] if uniform else memory.sample(batch_size, beta)
            out = self.update(batch)
            if not torch.isfinite(out["td_loss"]):
                break
            memory.update_priorities(batch.indices, out["td_errors"].cpu().numpy())
        return out, batch

    @torch.no_grad()
    def sync_target(self, tau: float | None = None) -> None:
        """theta^- <- tau theta + (1 - tau) theta^-  (tau = 1: the hard copy of the slide)."""
        tau = self.tau if tau is None else tau
        for target, online in self.sync_pairs:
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
                "updates": self.updates, "impl": type(self).impl}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        saved = state.get("impl", "fast")
        if saved != type(self).impl:
            allowed = "agent.aux_state_weight > 0" if saved == "aux_state" else f"agent.impl={saved}"
            raise ConfigError(f"the checkpoint's optimiser state is the {saved!r} update's, this agent is "
                             f"{type(self).impl!r}; allowed: {allowed} to resume it")
        self.q_network.load_state_dict(state["q_network"])
        self.target_network.load_state_dict(state["target_network"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.rng.bit_generator.state = state["rng"]
        self.updates = int(state["updates"])

    impl = "textbook"
