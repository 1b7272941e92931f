"""Tree-based fitted Q-iteration (Ernst, Geurts & Wehenkel, JMLR 2005): NFQ's loop, extra-trees as Q.

``agent=fqi_trees`` (= ``agent=nfq agent.regressor=extra_trees``).  The same outer loop, pattern
set D and targets as NFQ (``orbcatch/fitted_q/nfq.py``); only step 3 differs.  Iteration k:

1. collect episode(s) with the current Q_k (epsilon-greedy), add them to D;
2. targets from Q_k, held fixed (Q_0 = 0):  ``y_i = r_i + gamma (1 - terminated_i) max_b Q_k(s'_i, b)``
   (or the cost formulation, as NFQ);
3. Q_{k+1} = a **new** Extra-Trees ensemble (Geurts et al. 2006: split thresholds drawn at
   random, the best of K candidate features) regressed on the whole of D -- built from scratch
   every iteration, as in the paper, never warm started.

Ernst et al. regress on (s, a) pairs; with a handful of discrete actions we fit one ensemble per
action on the states where that action was taken (the usual variant: no split ever has to find
the action among the inputs).  Paper defaults: M = 50 trees, K = all inputs (``max_features=1.0``),
n_min = 2 (``min_samples_split``).  State vectors only: on pixels a tree split over 16k raw
pixels is not the paper's method (the config check refuses it).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import torch

from orbcatch.fitted_q.pattern_set import PatternSet
from orbcatch.fitted_q.targets import nfq_targets
from orbcatch.plugins import epsilon_greedy


def extra_trees(n_trees: int, min_samples_split: int, max_features: float, seed: int):
    from sklearn.ensemble import ExtraTreesRegressor  # the optional `trees` extra

    return ExtraTreesRegressor(n_estimators=n_trees, min_samples_split=min_samples_split,
                               max_features=max_features, random_state=seed, n_jobs=1)


def ensemble_mean(forest, x: np.ndarray) -> np.ndarray:
    """The forest's prediction, the mean over its trees, tree by tree: ``forest.predict`` on one
    state costs ~12 ms here (input checks and a joblib dispatch per call), this ~2 ms -- acting
    calls it every env step."""
    return np.mean([tree.predict(x, check_input=False) for tree in forest.estimators_], axis=0)


TREE_ARRAYS = ("children_left", "children_right", "feature", "threshold", "value")


def forest_arrays(forest: Any) -> list[dict[str, np.ndarray]]:
    """A fitted forest as plain arrays, one dict per tree (what a checkpoint stores): the
    children, split feature and threshold of every node and the leaf values -- all that
    ``predict`` reads."""
    if isinstance(forest, ArrayForest):
        return [dict(t.arrays) for t in forest.estimators_]
    trees = []
    for est in forest.estimators_:
        t = est.tree_
        trees.append({"children_left": np.asarray(t.children_left, dtype=np.int64),
                      "children_right": np.asarray(t.children_right, dtype=np.int64),
                      "feature": np.asarray(t.feature, dtype=np.int64),
                      "threshold": np.asarray(t.threshold, dtype=np.float64),
                      "value": np.asarray(t.value, dtype=np.float64).reshape(t.node_count)})
    return trees


class ArrayTree:
    """One regression tree from its arrays: ``predict`` walks all states down at once,
    ``x[feature] <= threshold`` to the left, as scikit-learn's own tree does."""

    def __init__(self, arrays: dict[str, np.ndarray]) -> None:
        self.arrays = {k: np.asarray(arrays[k]) for k in TREE_ARRAYS}
        n = len(self.arrays["children_left"])
        if any(len(v) != n for v in self.arrays.values()) or n == 0:
            raise ValueError("tree arrays of different lengths")
        children = np.concatenate([self.arrays["children_left"], self.arrays["children_right"]])
        if ((children != -1) & ((children <= 0) | (children >= n))).any():
            raise ValueError("tree children outside the tree")

        self.lists: tuple[list, ...] | None = None

    def predict(self, x: np.ndarray, check_input: bool = False) -> np.ndarray:  # noqa: ARG002 (sklearn's signature)
        if len(x) <= 4:  # acting: a walk in plain Python beats numpy's per-call cost
            if self.lists is None:
                self.lists = tuple(self.arrays[k].tolist() for k in TREE_ARRAYS)
            left, right, feature, threshold, value = self.lists
            out = np.empty(len(x))
            for i, row in enumerate(np.asarray(x, dtype=np.float64).tolist()):
                node = 0
                while left[node] != -1:
                    node = left[node] if row[feature[node]] <= threshold[node] else right[node]
                out[i] = value[node]
            return out
        a, node = self.arrays, np.zeros(len(x), dtype=np.int64)
        rows = np.arange(len(x))
        while True:
            left = a["children_left"][node]
            inner = left != -1
            if not inner.any():
                return a["value"][node]
            f = np.maximum(a["feature"][node], 0)
            go_left = x[rows, f].astype(np.float64) <= a["threshold"][node]
            node = np.where(inner, np.where(go_left, left, a["children_right"][node]), node)


class ArrayForest:
    """A loaded forest: ``estimators_`` of ``ArrayTree`` (what ``ensemble_mean`` needs)."""

    def __init__(self, trees: list[dict[str, np.ndarray]]) -> None:
        self.estimators_ = [ArrayTree(t) for t in trees]


class TreeFQIAgent:
    """Q_k as one Extra-Trees ensemble per action; ``fit`` is one fitted Q-iteration."""

    q_network = None  # no torch parameters (Run.log_start counts none)

    def __init__(self, n_actions: int, *, gamma: float = 0.99, n_trees: int = 50, min_samples_split: int = 2,
                 max_features: float = 1.0, cost: tuple[float, float] | None = None, seed: int = 0) -> None:
        self.n_actions, self.gamma, self.cost = n_actions, gamma, cost
        self.n_trees, self.min_samples_split, self.max_features = n_trees, min_samples_split, max_features
        self.sign = -1.0 if cost is not None else 1.0  # the greedy action minimises a cost
        self.forests: list[Any] | None = None  # None: Q_0 = 0 everywhere
        self.rng = np.random.default_rng(seed)
        self.seed, self.iterations, self.updates = seed, 0, 0

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        """Q_k(s, .) for a batch of states: (batch, n_actions); zeros before the first fit."""
        x = np.ascontiguousarray(np.asarray(obs, dtype=np.float32).reshape(len(obs), -1))
        if self.forests is None:
            return np.zeros((len(x), self.n_actions), dtype=np.float32)
        return np.stack([np.zeros(len(x)) if f is None else ensemble_mean(f, x) for f in self.forests], axis=1)

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator | None = None) -> np.ndarray:
        return epsilon_greedy(lambda: (self.sign * self.q_values(obs)).argmax(axis=1), len(obs), self.n_actions,
                              epsilon, self.rng if rng is None else rng)

    def targets(self, patterns: PatternSet) -> np.ndarray:
        """Step 2: y_i from the fixed Q_k (the same formula as NFQ's, ``nfq_targets``)."""
        n = len(patterns)
        next_q = torch.as_tensor(self.q_values(patterns.states[patterns.next_index[:n]]), dtype=torch.float32)
        y = nfq_targets(torch.as_tensor(patterns.rewards[:n]), torch.as_tensor(patterns.terminated[:n]),
                        next_q, self.gamma, self.cost)
        return y.numpy()

    def fit(self, patterns: PatternSet) -> dict[str, float]:
        """One iteration: targets from Q_k, then new ensembles Q_{k+1} on all of D."""
        start, n = time.perf_counter(), len(patterns)
        y = self.targets(patterns)
        x = patterns.states[patterns.state_index[:n]].reshape(n, -1).astype(np.float32)
        actions = patterns.actions[:n]
        forests, squared = [], 0.0
        for a in range(self.n_actions):
            taken = actions == a
            if not taken.any():  # an action never tried: Q(., a) = 0
                forests.append(None)
                continue
            forest = extra_trees(self.n_trees, self.min_samples_split, self.max_features,
                                 self.seed + 1000 * self.iterations + a)
            forest.fit(x[taken], y[taken])
            squared += float(((ensemble_mean(forest, x[taken]) - y[taken]) ** 2).sum())
            forests.append(forest)
        self.forests = forests
        self.iterations += 1
        self.updates += 1
        return {"td_loss": squared / n, "q_values": float(y.mean()),
                "fit_seconds": time.perf_counter() - start, "patterns": float(n)}

    def target_lag(self) -> float:
        return 0.0  # Q_k is replaced after every fit

    def state_dict(self) -> dict[str, Any]:
        """Plain data only: each tree as its arrays (``forest_arrays``), never a pickle."""
        forests = None if self.forests is None else [None if f is None else forest_arrays(f) for f in self.forests]
        return {"forests": forests, "rng": self.rng.bit_generator.state,
                "iterations": self.iterations, "updates": self.updates}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        forests = state["forests"]
        if isinstance(forests, (bytes, bytearray)):
            raise ValueError("forests are a pickle (the old format); allowed: arrays (python -m "
                             "orbcatch.tools.convert_checkpoint converts a file you trust)")
        self.forests = None if forests is None else [None if f is None else ArrayForest(f) for f in forests]
        self.rng.bit_generator.state = state["rng"]
        self.iterations, self.updates = int(state["iterations"]), int(state["updates"])
