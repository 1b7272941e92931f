"""Task 4, the policy: a worked example of your own exploration.

    python train.py exploration=boltzmann
    python train.py exploration._target_=examples.student.exploration.Boltzmann +exploration.temperature=0.5

An exploration policy is called every step as ``policy(q_values, global_step, rng)`` with
q_values (n_envs, n_actions) and returns (n_envs,) integer actions; ``rng`` is the run's
generator.  An ``epsilon`` attribute is logged as ``charts/epsilon``.
"""

from __future__ import annotations

import numpy as np


class Boltzmann:
    """Softmax exploration: pi(a|s) = exp(Q(s,a)/T) / sum_b exp(Q(s,b)/T) (Sutton & Barto 2.3).

    T falls linearly from ``temperature`` to ``final_temperature`` over ``decay_steps``.
    ``epsilon`` is reported as 1 - mean_s max_a pi(a|s): the chance of a non-greedy action,
    the number that plays epsilon's role on the charts.
    """

    def __init__(self, temperature: float = 1.0, final_temperature: float = 0.05,
                 decay_steps: int = 60000) -> None:
        if temperature <= 0 or final_temperature <= 0:
            raise ValueError(f"temperatures {temperature}, {final_temperature}; allowed: > 0")
        self.start, self.end, self.decay_steps = temperature, final_temperature, max(int(decay_steps), 1)
        self.epsilon = 1.0

    def temperature(self, global_step: int) -> float:
        return self.start + (self.end - self.start) * min(global_step / self.decay_steps, 1.0)

    def __call__(self, q_values: np.ndarray, global_step: int, rng: np.random.Generator) -> np.ndarray:
        logits = q_values / self.temperature(global_step)
        logits = logits - logits.max(axis=1, keepdims=True)  # exp without overflow
        pi = np.exp(logits)
        pi /= pi.sum(axis=1, keepdims=True)  # (n_envs, n_actions)
        self.epsilon = float(1.0 - pi.max(axis=1).mean())
        u = rng.random((len(pi), 1))
        return (u > pi.cumsum(axis=1)).sum(axis=1).clip(max=pi.shape[1] - 1)  # inverse-CDF sampling
