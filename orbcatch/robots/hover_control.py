"""The hover policy class, the human "pilot", and flights in the true (pymunk) world.

"Very simple policy class; edges obtained by human prior knowledge; learns more or less linear
gains of the controller" (lecture 001, [Ng04]).  Here the edges are: the horizontal error and
velocity set a desired tilt, the tilt error and rate set the cyclic, the height error and climb
rate set the collective -- six gains, nothing else:

    theta_des = clip(k_x (x - x*) + k_vx vx, -0.4, 0.4)
    a_1 = k_theta (theta_des - theta) - k_omega omega        (cyclic)
    a_0 = k_z (z* - z) - k_vz vz                              (collective)

The pilot flies the same structure with hand-tuned gains and adds his own noise to each
action (a person is not a controller), which is also what makes his data informative.
"""

from __future__ import annotations

import numpy as np

from orbcatch.robots.helicopter import TARGET, HelicopterEnv, draw_start

GAIN_NAMES = ("k_x", "k_vx", "k_theta", "k_omega", "k_z", "k_vz")
GAIN_HIGH = np.array([1.0, 1.0, 10.0, 5.0, 3.0, 3.0])  # the search box is [0, GAIN_HIGH]
PILOT_GAINS = np.array([0.1, 0.15, 1.5, 0.5, 0.3, 0.4])  # hand-tuned: stable, slow, a bit sloppy


def hover_action(gains: np.ndarray, states: np.ndarray, inverted: bool = False) -> np.ndarray:
    """(m, 2) actions (collective, cyclic) of the six-gain controller for states (m, 6).
    Upside down (collective pitch reversed, see helicopter.py) the same loops hold around theta = pi."""
    k_x, k_vx, k_theta, k_omega, k_z, k_vz = np.asarray(gains, dtype=np.float64)
    s = np.atleast_2d(states)
    theta_des = np.clip(k_x * (s[:, 0] - TARGET[0]) + k_vx * s[:, 3], -0.4, 0.4)
    reference = np.pi if inverted else 0.0
    cyclic = k_theta * (theta_des - (s[:, 2] - reference)) - k_omega * s[:, 5]
    collective = k_z * (TARGET[1] - s[:, 1]) - k_vz * s[:, 4]
    return np.clip(np.stack([collective, cyclic], axis=1), -1.0, 1.0)


def fly(gains: np.ndarray, seed: int, steps: int, wind_std: float, action_noise: float = 0.0,
        inverted: bool = False, frames: list | None = None) -> dict[str, np.ndarray]:
    """One flight in the true world from the start state and wind of ``seed``; the pilot's own
    noise (N(0, action_noise^2) per action) comes from the same seed.  Returns the arrays."""
    env = HelicopterEnv(wind_std=wind_std, inverted=inverted,
                        render_mode="rgb_array" if frames is not None else None)
    rng = np.random.default_rng([seed, 7])
    obs, _ = env.reset(seed=seed)
    states, actions, rewards, crashed = [env.state()], [], [], False
    for _ in range(steps):
        a = hover_action(gains, states[-1], inverted)[0] + action_noise * rng.standard_normal(2)
        a = np.clip(a, -1, 1)
        _, r, crashed, _, _ = env.step(a)
        states.append(env.state())
        actions.append(a)
        rewards.append(r)
        if frames is not None and len(actions) % 3 == 0:
            frames.append(env.render())
        if crashed:
            break
    return {"states": np.array(states), "actions": np.array(actions), "rewards": np.array(rewards),
            "crashed": np.array(crashed)}


def position_error(states: np.ndarray) -> float:
    """RMS distance (m) of the helicopter from the hover target over a flight."""
    return float(np.sqrt(np.mean(np.sum((states[:, :2] - TARGET) ** 2, axis=1))))


def pilot_data(seconds: float, wind_std: float, action_noise: float, seed: int,
               inverted: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s, a, s') of the pilot's flights, 10 s each, ``seconds`` in all (391 s on the slide)."""
    S, A, S2 = [], [], []
    for k in range(max(1, round(seconds / 10.0))):
        flight = fly(PILOT_GAINS, seed * 1000 + k, 500, wind_std, action_noise, inverted)
        n = len(flight["actions"])
        S.append(flight["states"][:n])
        A.append(flight["actions"])
        S2.append(flight["states"][1:n + 1])
    return np.concatenate(S), np.concatenate(A), np.concatenate(S2)


__all__ = ["GAIN_HIGH", "GAIN_NAMES", "PILOT_GAINS", "draw_start", "fly", "hover_action", "pilot_data",
           "position_error"]
