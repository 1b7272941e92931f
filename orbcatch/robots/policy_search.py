"""Policy search by evaluations only: Kohl & Stone's policy gradient and its three peers.

Every method maximises a (noisy) objective ``J(x)`` over the box [0, 1]^N (the gait parameters
scaled to their physical ranges, ``gait_search.py``) and spends the same currency: one call of
``J`` is one evaluation (one walking trial on the robot).  Each returns a :class:`SearchTrace`:
after every iteration, the evaluations spent so far and the policy the method would hand back
then (its *incumbent*), so that the benchmark can compare speed reached against evaluations.

Kohl & Stone (2004), lecture 001's "Quadruped Locomotion" slides:

1. from pi = {theta_1..theta_N} generate t = 15 random policies R_i = {theta_n + Delta_n},
   each Delta_n drawn from {+eps, 0, -eps};
2. evaluate each R_i (on the Aibo: 3 walking trials, averaged);
3. per parameter n, group the R_i by the sign of their Delta_n and average each group's scores:
   Avg+_n, Avg0_n, Avg-_n;  A_n = 0 if Avg0_n > Avg+_n and Avg0_n > Avg-_n, else Avg+_n - Avg-_n;
4. pi <- pi + eta * A / |A|  (a step of fixed size eta, in the gradient's direction).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from orbcatch.errors import ConfigError

Objective = Callable[[np.ndarray], float]


@dataclass
class SearchTrace:
    """``evaluations[k]``: evaluations spent after iteration k; ``incumbents[k]``: the policy
    the method would return then; ``estimates[k]``: the method's own (noisy) value of it."""

    evaluations: list[int] = field(default_factory=list)
    incumbents: list[np.ndarray] = field(default_factory=list)
    estimates: list[float] = field(default_factory=list)

    def record(self, spent: int, x: np.ndarray, estimate: float) -> None:
        self.evaluations.append(int(spent))
        self.incumbents.append(np.array(x, dtype=np.float64))
        self.estimates.append(float(estimate))

    @property
    def best(self) -> np.ndarray:
        return self.incumbents[-1]


def check_search(eps: float | None = None, eta: float | None = None, t: int | None = None,
                 repeats: int | None = None, budget: int | None = None) -> None:
    """One ``ConfigError`` line for a step size, perturbation count or budget out of range."""
    for key, value in (("eps", eps), ("eta", eta)):
        if value is not None and not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ConfigError(f"agent.{key} = {value!r} is out of range; allowed: a number > 0")
    for key, value in (("t", t), ("repeats", repeats), ("budget", budget)):
        if value is not None and not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise ConfigError(f"agent.{key} = {value!r} is out of range; allowed: an integer >= 1")


def kohl_stone_gradient(signs: np.ndarray, scores: np.ndarray) -> np.ndarray:
    """The per-parameter estimate A (N,) from the t perturbations' signs (t, N) in {-1, 0, +1}
    and their scores (t,).  A parameter whose + or - group is empty gets A_n = 0 (no contrast)."""
    signs, scores = np.asarray(signs), np.asarray(scores, dtype=np.float64)
    n = signs.shape[1]
    A = np.zeros(n)
    for j in range(n):
        plus, zero, minus = (scores[signs[:, j] == s] for s in (1, 0, -1))
        if len(plus) == 0 or len(minus) == 0:
            continue
        avg_plus, avg_minus = plus.mean(), minus.mean()
        if len(zero) and zero.mean() > avg_plus and zero.mean() > avg_minus:
            continue  # the 0-group is best: leave theta_n where it is
        A[j] = avg_plus - avg_minus
    return A


def mean_of(objective: Objective, x: np.ndarray, repeats: int) -> float:
    return float(np.mean([objective(x) for _ in range(repeats)]))


def kohl_stone(objective: Objective, x0: np.ndarray, budget: int, rng: np.random.Generator, *,
               eps: float = 0.05, eta: float = 0.1, t: int = 15, repeats: int = 3) -> SearchTrace:
    """Kohl & Stone's policy-gradient gait search (module docstring), ``budget`` evaluations."""
    check_search(eps=eps, eta=eta, t=t, repeats=repeats, budget=budget)
    x, spent, trace = np.clip(np.asarray(x0, dtype=np.float64), 0, 1), 0, SearchTrace()
    trace.record(0, x, np.nan)
    while spent + t * repeats <= budget:
        signs = rng.integers(-1, 2, size=(t, len(x)))                  # (t, N) in {-1, 0, +1}
        scores = np.array([mean_of(objective, np.clip(x + eps * s, 0, 1), repeats) for s in signs])
        spent += t * repeats
        A = kohl_stone_gradient(signs, scores)
        norm = np.linalg.norm(A)
        if norm > 0:
            x = np.clip(x + eta * A / norm, 0, 1)
        trace.record(spent, x, float(scores.mean()))
    return trace


def random_search(objective: Objective, x0: np.ndarray, budget: int, rng: np.random.Generator, *,
                  repeats: int = 3, record_every: int = 45) -> SearchTrace:
    """Uniform random policies in the box, each scored by ``repeats`` trials; keep the best."""
    check_search(repeats=repeats, budget=budget)
    best = np.clip(np.asarray(x0, dtype=np.float64), 0, 1)
    best_score, spent, trace = mean_of(objective, best, repeats), repeats, SearchTrace()
    trace.record(spent, best, best_score)
    while spent + repeats <= budget:
        x = rng.uniform(0, 1, len(best))
        score = mean_of(objective, x, repeats)
        spent += repeats
        if score > best_score:
            best, best_score = x, score
        if spent % record_every < repeats:
            trace.record(spent, best, best_score)
    return trace


def hill_climbing(objective: Objective, x0: np.ndarray, budget: int, rng: np.random.Generator, *,
                  eps: float = 0.05, repeats: int = 3, record_every: int = 45) -> SearchTrace:
    """Random-mutation hill climbing: x' = x + N(0, eps^2 I); move when x' scores better."""
    check_search(eps=eps, repeats=repeats, budget=budget)
    x = np.clip(np.asarray(x0, dtype=np.float64), 0, 1)
    score, spent, trace = mean_of(objective, x, repeats), repeats, SearchTrace()
    trace.record(spent, x, score)
    while spent + repeats <= budget:
        candidate = np.clip(x + rng.normal(0, eps, len(x)), 0, 1)
        cand_score = mean_of(objective, candidate, repeats)
        spent += repeats
        if cand_score > score:
            x, score = candidate, cand_score
        if spent % record_every < repeats:
            trace.record(spent, x, score)
    return trace


def cma_es(objective: Objective, x0: np.ndarray, budget: int, rng: np.random.Generator, *,
           eps: float = 0.05, repeats: int = 3) -> SearchTrace:
    """CMA-ES (Hansen) from the ``cma`` library, bounded to the box; sigma0 = 2 eps; each candidate
    scored by ``repeats`` trials; the incumbent is the distribution's mean (``xfavorite``)."""
    import cma

    check_search(eps=eps, repeats=repeats, budget=budget)
    x0 = np.clip(np.asarray(x0, dtype=np.float64), 0, 1)
    es = cma.CMAEvolutionStrategy(x0, 2 * eps, {"bounds": [0, 1], "seed": int(rng.integers(1, 2**31 - 1)),
                                                "verbose": -9})
    spent, trace = 0, SearchTrace()
    trace.record(0, x0, np.nan)
    while spent + es.popsize * repeats <= budget:
        candidates = es.ask()
        scores = [mean_of(objective, np.asarray(c), repeats) for c in candidates]
        spent += len(candidates) * repeats
        es.tell(candidates, [-s for s in scores])  # cma minimises
        trace.record(spent, np.clip(es.result.xfavorite, 0, 1), float(np.mean(scores)))
    return trace


METHODS: dict[str, Callable[..., SearchTrace]] = {
    "kohl_stone": kohl_stone, "random_search": random_search, "hill_climbing": hill_climbing, "cma_es": cma_es,
}
