"""PEGASUS hover search on the learned model, and the same policies flown in the true world.

``model_rollout``: the six-gain controller (``hover_control.py``, gains = u * GAIN_HIGH, u in
[0, 1]^6) flown for ``horizon`` steps in the LWLR model, every scenario at once; its return is the
sum of the quadratic hover reward.  ``true_rollout``: the same in the pymunk world, where a
scenario's xi drives the wind.  ``search`` runs one optimiser on PEGASUS scenarios or on fresh
noise, with the same budget of policy evaluations (each = m rollouts).
"""

from __future__ import annotations

import numpy as np

from orbcatch.robots.helicopter import HelicopterEnv, draw_start, hover_reward
from orbcatch.robots.hover_control import GAIN_HIGH, hover_action
from orbcatch.robots.lwlr import LearnedHelicopter
from orbcatch.robots.pegasus import (
    FreshNoise,
    Pegasus,
    Rollout,
    Scenarios,
    finite_difference_ascent,
    random_hill_climbing,
)

STATE_CAP = 50.0  # a diverging model flight is held here, so that returns stay finite


def model_rollout(model: LearnedHelicopter, horizon: int, inverted: bool = False) -> Rollout:
    def rollout(u: np.ndarray, starts: np.ndarray, xi: np.ndarray) -> np.ndarray:
        gains = np.clip(u, 0, 1) * GAIN_HIGH
        s, total = np.array(starts, dtype=np.float64), np.zeros(len(starts))
        for t in range(horizon):
            a = hover_action(gains, s, inverted)
            s = np.clip(model.step(s, a, xi[:, t]), -STATE_CAP, STATE_CAP)
            total += hover_reward(s, a, inverted)
        return total
    return rollout


def true_rollout(wind_std: float, horizon: int, inverted: bool = False) -> Rollout:
    """The pymunk world; a crash ends the flight and the last reward counts for the steps left."""
    def rollout(u: np.ndarray, starts: np.ndarray, xi: np.ndarray) -> np.ndarray:
        gains = np.clip(u, 0, 1) * GAIN_HIGH
        env, out = HelicopterEnv(wind_std=wind_std, inverted=inverted), []
        for start, noise in zip(starts, xi):
            env.reset(options={"start": start, "xi": noise[:, :2]})
            total, s = 0.0, env.state()
            for t in range(horizon):
                _, r, crashed, _, _ = env.step(hover_action(gains, s, inverted)[0])
                s, total = env.state(), total + r
                if crashed:
                    total += r * (horizon - t - 1)
                    break
            out.append(total)
        return np.array(out)
    return rollout


def start_fn(inverted: bool):
    return lambda rng, m: draw_start(rng, m, inverted)


def search(rollout: Rollout, optimiser: str, noise: str, m: int, budget: int, horizon: int, seed: int,
           x0: np.ndarray, inverted: bool = False, step: float = 0.1, delta: float = 0.02,
           sigma: float = 0.05) -> tuple[np.ndarray, list[tuple[int, np.ndarray]]]:
    """One policy search: ``noise`` = "pegasus" (fixed scenarios) or "fresh" (new ones every call)."""
    rng = np.random.default_rng(seed)
    if noise == "pegasus":
        J = Pegasus(rollout, Scenarios.draw(m, horizon, 3, start_fn(inverted), rng))
    else:
        J = FreshNoise(rollout, m, horizon, 3, start_fn(inverted), rng)
    if optimiser == "finite_difference":
        path = finite_difference_ascent(J, x0, budget, delta=delta, step=step)
    else:
        path = random_hill_climbing(J, x0, budget, rng, sigma=sigma)
    return path[-1][1], path


def held_out_value(rollout: Rollout, u: np.ndarray, m: int, horizon: int, seed: int,
                   inverted: bool = False) -> float:
    """Mean return on m scenarios drawn from ``seed`` (kept apart from every search's scenarios)."""
    sc = Scenarios.draw(m, horizon, 3, start_fn(inverted), np.random.default_rng([seed, 99]))
    return float(np.mean(rollout(u, sc.starts, sc.xi)))
