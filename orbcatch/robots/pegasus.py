"""PEGASUS [Ng & Jordan 2000]: policy search on fixed scenarios, and two optimisers to run on it.

"The value of a policy in a stochastic environment is hard to estimate -> a stochastic
optimisation process.  PEGASUS: for all policy evaluation trials use a fixed set of start
states (scenarios) and 'fixed randomization' -> a deterministic optimisation process, which
any optimisation method solves (gradient ascent, random hill climbing).  Only works for
simulations!" (lecture 001).

A simulator whose step reads its randomness from an argument, s' = f(s, a, xi), becomes a
deterministic function of the policy once the start states s_0^(i) and the numbers xi_t^(i) of m
scenarios are drawn in advance:  V_hat(pi) = 1/m sum_i sum_t R(s_t^(i), a_t^(i)).  Drawing them
afresh for every evaluation (``FreshNoise``) is the ordinary Monte-Carlo estimate it replaces.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from orbcatch.errors import ConfigError

# returns (m,) of a policy's parameters from starts (m, d) and random numbers (m, H, k)
Rollout = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def check_scenarios(m: object, key: str = "agent.scenarios") -> int:
    if not (isinstance(m, int) and not isinstance(m, bool) and m >= 1):
        raise ConfigError(f"{key} = {m!r} is out of range; allowed: an integer >= 1 (PEGASUS needs scenarios)")
    return m


@dataclass(frozen=True)
class Scenarios:
    """m fixed scenarios: start states (m, d) and every random number a rollout reads (m, H, k)."""

    starts: np.ndarray
    xi: np.ndarray

    @classmethod
    def draw(cls, m: int, horizon: int, k: int, draw_start: Callable[[np.random.Generator, int], np.ndarray],
             rng: np.random.Generator) -> Scenarios:
        check_scenarios(m)
        return cls(np.asarray(draw_start(rng, m)), rng.standard_normal((m, horizon, k)))


class Pegasus:
    """V_hat(theta) on fixed scenarios: the same theta gives the same value, bit for bit."""

    def __init__(self, rollout: Rollout, scenarios: Scenarios) -> None:
        self.rollout, self.scenarios, self.calls = rollout, scenarios, 0

    def __call__(self, theta: np.ndarray) -> float:
        self.calls += 1
        return float(np.mean(self.rollout(theta, self.scenarios.starts, self.scenarios.xi)))


class FreshNoise(Pegasus):
    """The same estimate with m new scenarios at every call: an unbiased but noisy objective."""

    def __init__(self, rollout: Rollout, m: int, horizon: int, k: int, draw_start, rng: np.random.Generator) -> None:
        super().__init__(rollout, Scenarios.draw(m, horizon, k, draw_start, rng))
        self.m, self.horizon, self.k, self.draw_start, self.rng = m, horizon, k, draw_start, rng

    def __call__(self, theta: np.ndarray) -> float:
        self.scenarios = Scenarios.draw(self.m, self.horizon, self.k, self.draw_start, self.rng)
        return super().__call__(theta)


def finite_difference_ascent(J: Callable[[np.ndarray], float], x0: np.ndarray, budget: int, *,
                             delta: float = 0.02, step: float = 0.1, low: float = 0.0,
                             high: float = 1.0) -> list[tuple[int, np.ndarray]]:
    """Gradient ascent by central differences, g_n = (J(x + delta e_n) - J(x - delta e_n)) / (2 delta),
    a normalised step x <- x + step g/|g|, kept if J rises, else the step shrinks by 0.6.
    Costs 2N + 1 evaluations per iteration; returns [(evaluations, x)] after each."""
    x = np.clip(np.asarray(x0, dtype=np.float64), low, high)
    value, spent, path = J(x), 1, []
    path.append((spent, x.copy()))
    n = len(x)
    while spent + 2 * n + 1 <= budget:
        g = np.array([(J(np.clip(x + delta * e, low, high)) - J(np.clip(x - delta * e, low, high))) / (2 * delta)
                      for e in np.eye(n)])
        spent += 2 * n
        norm = np.linalg.norm(g)
        candidate = np.clip(x + step * g / norm, low, high) if norm > 0 else x
        cand_value = J(candidate)
        spent += 1
        if cand_value > value:
            x, value = candidate, cand_value
        else:
            step *= 0.6
        path.append((spent, x.copy()))
    return path


def random_hill_climbing(J: Callable[[np.ndarray], float], x0: np.ndarray, budget: int, rng: np.random.Generator,
                         *, sigma: float = 0.05, low: float = 0.0, high: float = 1.0) -> list[tuple[int, np.ndarray]]:
    """x' = x + N(0, sigma^2 I); move when J(x') > J(x).  Returns [(evaluations, x)]."""
    x = np.clip(np.asarray(x0, dtype=np.float64), low, high)
    value, spent, path = J(x), 1, []
    path.append((spent, x.copy()))
    while spent < budget:
        candidate = np.clip(x + rng.normal(0, sigma, len(x)), low, high)
        cand_value = J(candidate)
        spent += 1
        if cand_value > value:
            x, value = candidate, cand_value
        path.append((spent, x.copy()))
    return path


OPTIMISERS = ("finite_difference", "hill_climbing")
