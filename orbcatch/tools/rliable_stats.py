"""Few-seed statistics with rliable (Agarwal et al., "Deep RL at the Edge of the Statistical Precipice", 2021).

Every cross-seed figure of the sweep report and the agent benchmark comes from here:

* ``interval_estimates``: the interquartile mean (IQM, the 25% trimmed mean: the middle half of
  the runs) and the median over runs, each with a 95% *stratified bootstrap* confidence interval
  (percentile method; runs resampled with replacement within each task, here one task);
* ``iqm_curve``: the same IQM and interval at every point of a learning curve;
* ``probability_of_improvement``: P(X > Y), the Mann-Whitney U statistic over all run pairs
  divided by ``n_x n_y`` (ties count 1/2), with its bootstrap interval (runs of X and of Y
  resampled independently);
* ``plot_performance_profiles``: the score distribution ``F(tau) = fraction of runs with
  score > tau`` with its bootstrap band, one line per configuration.

With one task, rliable's ``aggregate_median`` (the median of the per-task means) is the mean
over runs, so the median here is the median of the runs themselves, bootstrapped the same way.
IQM cuts ``int(n / 4)`` runs at each end (scipy's ``trim_mean``): with 2 or 3 seeds it is the mean.
rliable draws its resamples from NumPy's global generator; ``seeded`` fixes it (and restores it),
so that a report is the same every time it is written.

Speed: the bootstrap is rliable's (``rly.get_interval_estimates``); the statistic it evaluates on
each of the ``REPS`` resamples is ours.  rliable's ``aggregate_iqm`` and ``probability_of_improvement``
go through scipy's ``trim_mean`` and ``mannwhitneyu`` (1-4 ms a call, so 2,000 resamples of a
three-config report took ~40 s); ``iqm`` and ``improvement`` below are the same formulas in
NumPy (tests/test_rliable_stats.py checks them equal to rliable's on random scores with ties).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np

REPS = 2000  # bootstrap resamples per interval (rliable's own default is 50000: minutes on 2 cores)


def iqm(runs: np.ndarray) -> float:
    """rliable's ``aggregate_iqm`` (``trim_mean(runs, 0.25, axis=None)``): the mean of the runs left
    after cutting ``int(n / 4)`` at each end."""
    flat = np.sort(np.asarray(runs, dtype=float), axis=None)
    cut = int(0.25 * flat.size)
    return float(flat[cut:flat.size - cut].mean())


def improvement(x: np.ndarray, y: np.ndarray) -> float:
    """rliable's ``probability_of_improvement`` on (runs, tasks) arrays: per task the Mann-Whitney
    U of X over Y divided by ``n_x n_y``, i.e. the share of run pairs with x > y, ties counting 1/2;
    then the mean over tasks."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    greater = (x[:, None, :] > y[None, :, :]).mean(axis=(0, 1))
    ties = (x[:, None, :] == y[None, :, :]).mean(axis=(0, 1))
    return float(np.mean(greater + 0.5 * ties))


@contextlib.contextmanager
def seeded(seed: int) -> Iterator[None]:
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def _runs(scores: Sequence[float]) -> np.ndarray:
    """rliable's layout: (num_runs, num_tasks), here one task."""
    return np.asarray(scores, dtype=float).reshape(-1, 1)


def interval_estimates(scores: Mapping[str, Sequence[float]], reps: int = REPS, seed: int = 0
                       ) -> dict[str, dict[str, float]]:
    """Per key: ``iqm``, ``iqm_low``, ``iqm_high``, ``median``, ``median_low``, ``median_high``, ``n``.
    Keys without runs are left out."""
    from rliable import library as rly

    def iqm_and_median(runs: np.ndarray) -> np.ndarray:
        return np.array([iqm(runs), np.median(runs)])

    data = {key: _runs(v) for key, v in scores.items() if len(v)}
    if not data:
        return {}
    with seeded(seed):
        points, intervals = rly.get_interval_estimates(data, iqm_and_median, reps=reps)
    return {key: {"n": len(data[key]), "iqm": float(points[key][0]), "iqm_low": float(intervals[key][0, 0]),
                  "iqm_high": float(intervals[key][1, 0]), "median": float(points[key][1]),
                  "median_low": float(intervals[key][0, 1]), "median_high": float(intervals[key][1, 1])}
            for key in data}


def iqm_curve(curves: np.ndarray, reps: int = REPS, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(iqm, low, high) at every point of ``curves`` (seeds x points), as rliable's sample-efficiency curves."""
    from rliable import library as rly
    from scipy.stats import trim_mean

    runs = np.asarray(curves, dtype=float)[:, None, :]  # (runs, 1 task, points)
    with seeded(seed):
        points, intervals = rly.get_interval_estimates(
            {"curve": runs}, lambda r: trim_mean(r[:, 0, :], 0.25, axis=0), reps=reps)
    return points["curve"], intervals["curve"][0], intervals["curve"][1]


def probability_of_improvement(x: Sequence[float], y: Sequence[float], reps: int = REPS, seed: int = 0
                               ) -> tuple[float, float, float]:
    """(P(X > Y), low, high): the chance that a run of X scores above a run of Y."""
    from rliable import library as rly

    with seeded(seed):
        points, intervals = rly.get_interval_estimates(
            {"x_over_y": [_runs(x), _runs(y)]}, lambda a, b: np.array([improvement(a, b)]), reps=reps)
    return float(points["x_over_y"][0]), float(intervals["x_over_y"][0, 0]), float(intervals["x_over_y"][1, 0])


def performance_profiles(scores: Mapping[str, Sequence[float]], taus: np.ndarray, reps: int = REPS, seed: int = 0
                         ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Per key: F(tau) = fraction of runs with score > tau, and its (2, len(taus)) bootstrap band."""
    from rliable import library as rly

    data = {key: _runs(v) for key, v in scores.items() if len(v)}
    taus = np.asarray(taus, dtype=float)
    with seeded(seed):
        return rly.create_performance_profile(
            data, taus, reps=reps, custom_profile_func=lambda runs, t: (runs.reshape(-1, 1) > t[None, :]).mean(0))


def plot_performance_profiles(scores: Mapping[str, Sequence[float]], path: Path, xlabel: str = "score",
                              title: str = "", reps: int = REPS, seed: int = 0) -> None:
    """The picture: one score distribution per key, 95% bands, over the range of all scores."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    values = np.concatenate([np.asarray(v, dtype=float) for v in scores.values() if len(v)])
    span = max(float(values.max() - values.min()), 1e-9)
    taus = np.linspace(values.min() - 0.05 * span, values.max() + 0.05 * span, 101)
    profiles, bands = performance_profiles(scores, taus, reps=reps, seed=seed)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    plot_utils.plot_performance_profiles(profiles, taus, performance_profile_cis=bands, ax=ax, xlabel=xlabel,
                                         ylabel=r"fraction of runs with score $> \tau$", labelsize="medium",
                                         ticklabelsize="medium")
    ax.legend(fontsize="small", loc="lower left")
    ax.set_title(title or "performance profiles (score distributions), 95% stratified-bootstrap bands",
                 fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
