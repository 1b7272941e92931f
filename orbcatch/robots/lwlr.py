"""Locally weighted linear regression (LWLR) and the learned helicopter model built on it.

"Learn transition probabilities P(s_t+1 | s_t, a_t): supervised learning with locally weighted
linear regression; model Gaussian noise for a stochastic model" (lecture 001, [Ng04]).

LWLR (Cleveland 1979; Atkeson, Moore & Schaal 1997): for a query q, weight every training point
by a Gaussian kernel w_i = exp(-|D (x_i - q)|^2 / (2 tau^2)) (D scales each input by its
standard deviation) and solve the weighted, slightly ridged least squares

    beta(q) = (X^T W X + lambda I)^-1 X^T W Y,   X = [1, x_i],   y_hat(q) = [1, q] beta(q).

A linear system is recovered exactly (every local fit is the global one); a non-linear one is
followed by a different line near every query.
"""

from __future__ import annotations

import numpy as np

from orbcatch.robots.helicopter import DT


class LWLR:
    """LWLR for many queries at once: ``predict(Q)`` solves one weighted fit per row of Q."""

    def __init__(self, X: np.ndarray, Y: np.ndarray, tau: float = 1.0, ridge: float = 1e-9) -> None:
        X, Y = np.asarray(X, dtype=np.float64), np.asarray(Y, dtype=np.float64)
        self.scale = 1.0 / np.maximum(X.std(axis=0), 1e-9)
        self.Xs = X * self.scale                                   # (N, d) scaled inputs
        self.tau, self.ridge = float(tau), float(ridge)
        X1 = np.hstack([np.ones((len(X), 1)), X])                  # (N, d + 1)
        self.d1, self.k = X1.shape[1], Y.shape[1]
        self.XX = (X1[:, :, None] * X1[:, None, :]).reshape(len(X), -1)   # (N, (d+1)^2)
        self.XY = (X1[:, :, None] * Y[:, None, :]).reshape(len(X), -1)    # (N, (d+1) k)

    def weights(self, Q: np.ndarray) -> np.ndarray:
        """(m, N) Gaussian kernel weights of the training points for each query (up to a factor
        per query, which the weighted least squares do not see)."""
        Qs = np.atleast_2d(Q) * self.scale
        sq = np.maximum((Qs ** 2).sum(1)[:, None] - 2 * Qs @ self.Xs.T + (self.Xs ** 2).sum(1)[None, :], 0.0)
        sq -= sq.min(axis=1, keepdims=True)  # a common factor per query: beta is unchanged, nothing underflows
        return np.exp(-sq / (2 * self.tau ** 2))

    def predict(self, Q: np.ndarray) -> np.ndarray:
        """(m, k) predictions at the queries Q (m, d)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=np.float64))
        W = self.weights(Q)
        m = len(Q)
        A = (W @ self.XX).reshape(m, self.d1, self.d1)
        A += self.ridge * W.sum(1)[:, None, None] * np.eye(self.d1)  # ridge relative to the total weight
        B = (W @ self.XY).reshape(m, self.d1, self.k)
        beta = np.linalg.solve(A, B)                               # (m, d + 1, k)
        Q1 = np.hstack([np.ones((m, 1)), Q])
        return np.einsum("mi,mik->mk", Q1, beta)


def model_inputs(states: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """The model's inputs: (theta, vx, vz, omega, a_0, a_1).  Position is left out ("reduced
    to 8 dimensions: position can be estimated from velocities"): the dynamics do not depend on it."""
    s, a = np.atleast_2d(states), np.atleast_2d(actions)
    return np.hstack([s[:, 2:6], a])


class LearnedHelicopter:
    """s_t+1 = f(s_t, a_t) + noise, with f from LWLR on the pilot's data.

    The LWLR predicts the velocity changes (dvx, dvz, domega) of one 20 ms step; positions and
    angle follow by the same semi-implicit Euler step as the simulator (x' = x + v' dt).  The
    noise is Gaussian with the standard deviation of the one-step residuals on held-out data;
    ``step(states, actions, xi)`` reads it from xi ~ N(0, 1) (m, 3), so fixed xi = PEGASUS.
    """

    def __init__(self, S: np.ndarray, A: np.ndarray, S2: np.ndarray, tau: float = 1.0,
                 max_points: int = 1000, seed: int = 0) -> None:
        rng = np.random.default_rng(seed)
        order = rng.permutation(len(S))
        fit, held = order[:max_points], order[max_points:max_points + 500]
        X, Y = model_inputs(S, A), S2[:, 3:6] - S[:, 3:6]
        self.lwlr = LWLR(X[fit], Y[fit], tau=tau)
        if len(held) < 20:
            held = fit[:500]
        self.residual = Y[held] - self.lwlr.predict(X[held])
        self.noise_std = self.residual.std(axis=0)                 # (3,) Gaussian noise of the model
        Xg = np.hstack([np.ones((len(fit), 1)), X[fit]])          # one global line, for comparison
        beta, *_ = np.linalg.lstsq(Xg, Y[fit], rcond=None)
        self.linear_residual = Y[held] - np.hstack([np.ones((len(held), 1)), X[held]]) @ beta

    def step(self, states: np.ndarray, actions: np.ndarray, xi: np.ndarray | None = None) -> np.ndarray:
        s = np.atleast_2d(states)
        dv = self.lwlr.predict(model_inputs(s, actions))
        if xi is not None:
            dv = dv + self.noise_std * xi
        v = s[:, 3:6] + dv
        return np.hstack([s[:, 0:1] + v[:, 0:1] * DT, s[:, 1:2] + v[:, 1:2] * DT, s[:, 2:3] + v[:, 2:3] * DT, v])
