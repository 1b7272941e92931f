"""A student's DQN: Double DQN (van Hasselt et al. 2016) written as an override of the target.

    python train.py agent.agent_class=examples.student.dqn.HandWrittenDoubleDQN

The online network picks the next action, the target network values it:

    y = r + gamma^m (1 - done) Q(s', argmax_a' Q(s', a'; theta); theta^-)

(the built-in ``agent.double_dqn=true`` computes the same; tests/test_textbook_dqn.py checks it).
"""

from __future__ import annotations

import torch

from orbcatch.dqn.agent import DQNAgent


class HandWrittenDoubleDQN(DQNAgent):
    @torch.no_grad()
    def td_target(self, b: dict[str, torch.Tensor]) -> torch.Tensor:
        best = self.q_network(b["next_obs"]).argmax(dim=1, keepdim=True)      # a* from theta, (batch, 1)
        value = self.target_network(b["next_obs"]).gather(1, best).squeeze(1)  # Q(s', a*; theta^-)
        return b["rewards"] + b["discounts"] * (1.0 - b["dones"]) * value
