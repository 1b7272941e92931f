"""[Michels05] in three parts: depth from monocular cues, the 6-parameter steering policy, PEGASUS.

**Depth.** "Divide the image into 16 stripes; use features of the stripe and the neighbouring
stripes as input vectors; target values (shortest distance within a stripe) from simulation;
linear regression."  ``DepthRegression`` fits log d_i = w . [1, cues_i-1, cues_i, cues_i+1]
by least squares on random views of random forests.

**Policy** (lecture 001's table, theta_1..theta_6):

=======  =======================================================================  ===========
theta_1  sigma (in stripes) of the Gaussian smoothing of the predicted distances   [0.1, 4]
theta_2  if d_hat(alpha_chosen) < theta_2, take evasive action                     [0.5, 15] m
theta_3  the maximum change in steering angle per step                             [0.01, 0.5] rad
theta_4  evasive turn direction: weight of the current steering angle              [-1, 1]
theta_5  evasive turn direction: weight of d_hat(right-most) - d_hat(left-most)    [-1, 1]
theta_6  the fraction of top speed during an evasive turn                          [0.1, 1]
=======  =======================================================================  ===========

alpha_chosen is the stripe with the largest smoothed distance; the car steers towards it at full
throttle, or, if even that is nearer than theta_2, turns hard to the side
sign(theta_4 steer + theta_5 (d_right - d_left)) at theta_6 of top speed.

**PEGASUS.** A scenario is a forest, a start heading and every noise number of the cues; the
objective is the mean distance driven before a crash (at most ``seconds`` of driving).
"""

from __future__ import annotations

import numpy as np

from orbcatch.robots.car import (
    DT,
    N_STRIPES,
    STEER_MAX,
    STRIPE_ANGLES,
    CarEnv,
    draw_forest,
    monocular_cues,
    stripe_depths,
)

LOW = np.array([0.1, 0.5, 0.01, -1.0, -1.0, 0.1])
HIGH = np.array([4.0, 15.0, 0.5, 1.0, 1.0, 1.0])
HAND_WRITTEN = np.array([1.0, 3.0, 0.1, 0.0, 1.0, 0.5])  # smooth a little, evade at 3 m towards the open side


def neighbour_features(cues: np.ndarray) -> np.ndarray:
    """(16, 10): [1, cues of stripe i-1, i, i+1] (edges repeat the edge stripe)."""
    padded = np.vstack([cues[:1], cues, cues[-1:]])
    return np.hstack([np.ones((N_STRIPES, 1)), padded[:-2], padded[1:-1], padded[2:]])


class DepthRegression:
    """Linear regression of log depth on the stripe's and its neighbours' cues."""

    def __init__(self, views: int = 400, seed: int = 0, density: float = 1.0) -> None:
        rng = np.random.default_rng([seed, 11])
        X, y = [], []
        forest = draw_forest(rng, density, size=80.0)
        for _ in range(views):
            x, yy = rng.uniform(-30, 30, 2)
            depth, radius = stripe_depths(x, yy, rng.uniform(-np.pi, np.pi), forest)
            X.append(neighbour_features(monocular_cues(depth, radius, rng.standard_normal((N_STRIPES, 3)))))
            y.append(np.log(depth))
        self.X, self.y = np.vstack(X), np.concatenate(y)
        self.w, *_ = np.linalg.lstsq(self.X, self.y, rcond=None)
        resid = self.y - self.X @ self.w
        self.r2 = float(1 - resid.var() / self.y.var())
        self.rmse_log = float(np.sqrt(np.mean(resid ** 2)))

    def predict(self, cues: np.ndarray) -> np.ndarray:
        """(16,) predicted depths (m) from the (16, 3) cues."""
        return np.exp(np.clip(neighbour_features(cues) @ self.w, np.log(0.05), np.log(40.0)))


class SteeringPolicy:
    """The slide's 6-parameter policy on top of the depth regression."""

    def __init__(self, theta: np.ndarray, depth: DepthRegression) -> None:
        self.theta, self.depth, self.steer = np.asarray(theta, dtype=np.float64), depth, 0.0
        i = np.arange(N_STRIPES)
        sigma = self.theta[0]
        kernel = np.exp(-((i[:, None] - i[None, :]) ** 2) / (2 * sigma ** 2))
        self.smoother = kernel / kernel.sum(1, keepdims=True)

    def __call__(self, cues: np.ndarray) -> np.ndarray:
        _, threshold, max_change, w_steer, w_sides, evasive_throttle = self.theta
        d_hat = self.smoother @ self.depth.predict(cues)
        chosen = int(np.argmax(d_hat))
        if d_hat[chosen] < threshold:
            side = np.sign(w_steer * self.steer + w_sides * (d_hat[-1] - d_hat[0])) or 1.0
            desired, throttle = -side * STEER_MAX, evasive_throttle   # right-most wider -> turn right (< 0)
        else:
            desired, throttle = float(np.clip(-STRIPE_ANGLES[chosen] * 2, -STEER_MAX, STEER_MAX)), 1.0
        self.steer += float(np.clip(desired - self.steer, -max_change, max_change))
        return np.array([self.steer / STEER_MAX, throttle])


def drive(theta: np.ndarray, depth: DepthRegression, trees: np.ndarray, heading: float, xi: np.ndarray,
          seconds: float) -> dict[str, float]:
    """One run in a fixed scenario: distance (m) and time (s) to the first crash, or to the end."""
    env, policy = CarEnv(), SteeringPolicy(theta, depth)
    obs, _ = env.reset(options={"trees": trees, "heading": heading, "xi": xi})
    distance, steps = 0.0, round(seconds / DT)
    for t in range(steps):
        obs, r, crashed, _, _ = env.step(policy(env.cues))
        distance += r
        if crashed:
            return {"distance": distance, "time": (t + 1) * DT, "crashed": 1.0}
    return {"distance": distance, "time": seconds, "crashed": 0.0}


def draw_scenarios(m: int, seconds: float, rng: np.random.Generator, density: float = 1.0) -> list[tuple]:
    """m PEGASUS scenarios: (forest, start heading, the cues' noise for every step)."""
    steps = round(seconds / DT) + 1
    return [(draw_forest(rng, density, size=2 * 5.0 * seconds + 40), float(rng.uniform(-np.pi, np.pi)),
             rng.standard_normal((steps, N_STRIPES, 3))) for _ in range(m)]


def scenario_value(u: np.ndarray, depth: DepthRegression, scenarios: list[tuple], seconds: float) -> float:
    """The PEGASUS objective: mean distance before a crash over the fixed scenarios (u in [0, 1]^6)."""
    theta = LOW + np.clip(u, 0, 1) * (HIGH - LOW)
    return float(np.mean([drive(theta, depth, *sc, seconds)["distance"] for sc in scenarios]))
