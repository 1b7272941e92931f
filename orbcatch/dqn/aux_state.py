"""DQN with an auxiliary loss: predict the game's state vector from the frames.

The state-vector agent learns levels 2-4 that the pixel agent does not (docs/ladder.md): the
information is in the state, and the pixel network learns too little of it from the TD error
alone.  Lample & Chaplot (2017, "Playing FPS games with deep reinforcement learning") trained
their Doom DRQN with a second head that predicts game features (an enemy in view, ...) from the
conv features; Jaderberg et al. (2017, UNREAL) and Mirowski et al. (2017, depth prediction) add
auxiliary tasks to shape the representation the same way.  Here the second head is one linear
map g from the torso's features phi(s) to the state vector x(s) that ``obs_type="state"`` would
have observed (``OrbCatchEnv.state_vector``), and

    L(theta, g) = L_TD(theta) + lambda * mean_i || g(phi(s_i)) - x(s_i) ||^2       (loss)

with ``lambda = agent.aux_state_weight`` and the squared error summed over the state's d
entries (on level 2 with lambda = 1 the aux term is the larger one: 1.46 against a TD loss of
0.17 at 2.4k steps, 0.50 against 0.28 at 43k).  The Q-head, the targets and acting are the
textbook DQN's (``agent.py``); only training sees x(s), so the trained agent still plays from
pixels alone.  The targets are the env's true state, read with the frame and stored beside it in
the replay memory (``ReplayMemory(aux_dim=d)``).  Three choices to know:

* with random shifts (DrQ, ``agent.augment=random_shift``) the frame is shifted and its target is
  not: the head is asked for absolute positions from a frame moved by up to 4 pixels (about 0.1
  of the [-1, 1] range per coordinate on an 84-pixel frame);
* one gradient-norm clip covers theta and g together (``max_grad_norm``), so ``losses/grad_norm``
  is not comparable with a run without the aux loss;
* prioritized replay's importance weights scale the TD term only; priorities are TD errors.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from torch import nn

from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.networks import ConvQNetwork
from orbcatch.dqn.replay import ReplayBatch
from orbcatch.errors import ConfigError


class AuxStateDQNAgent(DQNAgent):
    """``DQNAgent`` + a linear head g: phi(s) -> x(s) trained with lambda times its squared error."""

    impl = "aux_state"

    def __init__(self, q_network: nn.Module, n_actions: int, *, aux_dim: int, aux_weight: float,
                 **kwargs: Any) -> None:
        if not isinstance(q_network, ConvQNetwork):
            raise ConfigError(f"agent.aux_state_weight > 0 needs a conv torso; model built a "
                              f"{type(q_network).__name__}; allowed: model=small_cnn or nature_cnn")
        n_features = q_network.head.fc.in_features if not q_network.head.dueling else \
            q_network.head.value[0].in_features
        if aux_dim < 1:
            raise ConfigError(f"the auxiliary state head needs the state's length, got aux_dim = {aux_dim}; "
                              "allowed: an integer >= 1 (OrbCatchEnv.state_size)")
        # g, on the agent's device before the optimiser (built in DQNAgent.__init__) sees it
        self.aux_head = nn.Linear(n_features, aux_dim, device=torch.device(kwargs.get("device", "cpu")))
        self.aux_weight = float(aux_weight)
        super().__init__(q_network, n_actions, **kwargs)

    def learned_parameters(self) -> list[nn.Parameter]:
        """theta and g: one optimiser and one gradient-norm clip over both."""
        return [*self.q_network.parameters(), *self.aux_head.parameters()]

    def update(self, batch: ReplayBatch) -> dict[str, Any]:
        """One gradient step on L_TD + lambda L_aux (the textbook update with one more term)."""
        if batch.aux is None:
            raise ValueError("AuxStateDQNAgent.update needs the replay memory's aux targets; "
                             "allowed: a ReplayMemory built with aux_dim = the state's length")
        b = self.tensors(batch)
        y = self.td_target(b)                                                   # (batch,)
        net = self.q_network
        features = net.torso(net.scale(b["obs"]))                               # phi(s)
        q = net.head(features).gather(1, b["actions"].unsqueeze(1)).squeeze(1)  # Q(s, a; theta)
        td_loss = self.loss(q, y, b["weights"])
        error = self.aux_head(features) - torch.as_tensor(batch.aux, device=self.device)  # (batch, d)
        aux_loss = error.square().sum(dim=1).mean()
        loss = td_loss + self.aux_weight * aux_loss
        self.optimizer.zero_grad()
        loss.backward()
        grad_norm = self.clip_gradient()
        self.optimizer.step()
        self.updates += 1
        return {"td_loss": td_loss.detach(), "aux_loss": aux_loss.detach(), "q_values": q.detach().mean(),
                "grad_norm": grad_norm, "td_errors": (y - q).detach()}

    @torch.no_grad()
    def predict_state(self, obs: np.ndarray) -> np.ndarray:
        """g(phi(s)) for a batch of observations: (batch, aux_dim), to see what the torso knows."""
        net = self.q_network
        return self.aux_head(net.torso(net.scale(torch.as_tensor(obs, device=self.device)))).cpu().numpy()

    def state_dict(self) -> dict[str, Any]:
        return {**super().state_dict(), "aux_head": self.aux_head.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        if state.get("impl") != self.impl:
            raise ConfigError(f"the checkpoint's agent is the {state.get('impl', 'fast')!r} update's, without the "
                              "auxiliary state head; allowed: agent.aux_state_weight=0 to load it")
        super().load_state_dict(state)
        self.aux_head.load_state_dict(state["aux_head"])


def state_targets(envs: Any) -> np.ndarray:
    """x(s) of every env's current observation, (n_envs, d): OrbCatch's ``state_vector``."""
    return np.stack(envs.call("state_vector"))
