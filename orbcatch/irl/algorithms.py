"""The three IRL methods behind one signature, as ``conf/agent/irl_<name>.yaml`` names them.

Each takes the world's known model (its MDP, whose true reward it never reads), the state
features and the demonstrations, and returns the learned reward R(s) (S,) and a log of its
progress (a number per iteration, for TensorBoard).  The keyword names are the config fields.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from orbcatch.irl.apprenticeship import projection_method
from orbcatch.irl.demonstrations import Demonstrations
from orbcatch.irl.features import empirical_feature_expectations
from orbcatch.irl.lp_irl import lp_irl
from orbcatch.irl.maxent import maxent_irl
from orbcatch.tabular.mdp import MDP

Learned = tuple[np.ndarray, dict[str, list[float]]]


def lp(mdp: MDP, phi: np.ndarray, demos: Demonstrations, *, gamma: float = 0.99, penalty: float = 1.05,
       r_max: float = 1.0, margin: float = 0.01) -> Learned:
    """Ng & Russell (2000): the expert's policy is the demonstrations' most frequent action per state."""
    policy, visited = demos.policy_estimate()
    result = lp_irl(mdp.P, policy, mdp.gamma, penalty=penalty, r_max=r_max, margin=margin,
                    constrained=visited, terminal=mdp.terminal)
    return result.reward, {"margins": result.margins.tolist()}


def projection(mdp: MDP, phi: np.ndarray, demos: Demonstrations, *, gamma: float = 0.99, epsilon: float = 1e-3,
               max_iterations: int = 100) -> Learned:
    """Abbeel & Ng (2004), the projection method: match the expert's discounted feature expectations."""
    mu_expert = empirical_feature_expectations(demos, phi, mdp.gamma)
    result = projection_method(mdp, phi, mu_expert, epsilon=epsilon, max_iterations=max_iterations)
    return result.reward, {"t": result.margins, "distance": result.distances}


def maxent(mdp: MDP, phi: np.ndarray, demos: Demonstrations, *, gamma: float = 0.99, lr: float = 0.1,
           iterations: int = 200, horizon: int = 100, causal: bool = False) -> Learned:
    """Ziebart et al. (2008): maximum-entropy paths, gradient ascent on the demonstrations' likelihood
    (``causal``: the causal-entropy backup of Ziebart 2010)."""
    result = maxent_irl(mdp, phi, demos, lr=lr, iterations=iterations, horizon=horizon, causal=causal)
    return result.reward, {"gradient_norm": result.gradient_norms}


ALGORITHMS: dict[str, Callable[..., Learned]] = {"lp_irl": lp, "projection": projection, "maxent": maxent}
