"""The gait-search objective: the walking speed of a 12-parameter gait on the pymunk quadruped.

"Estimation of the walking speed of a policy: automated process of the Aibos; each policy is
evaluated 3 times" (lecture 001).  One *evaluation* is one walking trial: the quadruped env,
reset with its own seed (floor friction, pushes), driven open loop by the gait for ``duration``
seconds; the speed is the forward distance the body covers after ``warmup`` seconds, divided by
the time.  A walker that falls ends its trial there: the distance so far counts, over the full
time.  The search methods see the gait in unit coordinates u in [0, 1]^12 (u = 0 at each
parameter's low end, 1 at its high end), so that one ``eps`` means the same fraction of every
parameter's range.
"""

from __future__ import annotations

import numpy as np

from orbcatch.robots.gait import HIGH, LOW, Gait
from orbcatch.robots.quadruped import QuadrupedEnv, targets_to_action


def to_physical(u: np.ndarray) -> np.ndarray:
    return np.clip(LOW + np.clip(u, 0, 1) * (HIGH - LOW), LOW, HIGH)  # no rounding past an end


def to_unit(theta: np.ndarray) -> np.ndarray:
    return (np.asarray(theta, dtype=np.float64) - LOW) / (HIGH - LOW)


def walking_trial(theta: np.ndarray, seed: int, duration: float = 3.0, warmup: float = 0.5,
                  env: QuadrupedEnv | None = None, frames: list | None = None) -> dict[str, float]:
    """One trial of gait ``theta`` (physical units): speed (m/s), distance, fallen."""
    gait = Gait(theta)
    env = env or QuadrupedEnv(render_mode="rgb_array" if frames is not None else None)
    env.reset(seed=int(seed), options={"joint_angles": gait.joint_targets(0.0)})
    steps, warm = round(duration / env.control_dt), round(warmup / env.control_dt)
    x_start, x, fallen = 0.0, 0.0, False
    for k in range(steps):
        _, _, fallen, _, info = env.step(targets_to_action(gait.joint_targets(k * env.control_dt)))
        x = info["x"]
        if k + 1 == warm:
            x_start = x
        if frames is not None and k % 2 == 0:
            frames.append(env.render())
        if fallen:
            break
    x_start = x_start if k + 1 >= warm else x
    return {"speed": (x - x_start) / (duration - warmup), "distance": x, "fallen": float(fallen)}


class WalkingSpeed:
    """J(u): one noisy walking trial per call, with a fresh trial seed from ``rng`` each time (the
    real robot), or -- with ``scenarios`` -- the mean over those fixed trial seeds (PEGASUS)."""

    def __init__(self, rng: np.random.Generator, duration: float = 3.0, scenarios: list[int] | None = None,
                 push_std: float = 0.1) -> None:
        self.rng, self.duration, self.scenarios = rng, duration, scenarios
        self.env = QuadrupedEnv(push_std=push_std)
        self.calls = 0

    def __call__(self, u: np.ndarray) -> float:
        self.calls += 1
        theta = to_physical(u)
        if self.scenarios is not None:
            return float(np.mean([walking_trial(theta, s, self.duration, env=self.env)["speed"]
                                  for s in self.scenarios]))
        return walking_trial(theta, int(self.rng.integers(2**31 - 1)), self.duration, env=self.env)["speed"]


def held_out_speeds(theta: np.ndarray, seeds: list[int], duration: float = 3.0, push_std: float = 0.1) -> list[float]:
    """The speeds on held-out trial seeds: how a benchmark or a run scores an incumbent."""
    env = QuadrupedEnv(push_std=push_std)
    return [walking_trial(theta, s, duration, env=env)["speed"] for s in seeds]


def held_out_speed(theta: np.ndarray, seeds: list[int], duration: float = 3.0, push_std: float = 0.1) -> float:
    return float(np.mean(held_out_speeds(theta, seeds, duration, push_std)))
