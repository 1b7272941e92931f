"""rliable's figures, checked by hand: IQM and median with stratified-bootstrap intervals, the
probability of improvement, performance profiles, and a sweep report built on synthetic job folders."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from orbcatch.tools import rliable_stats
from orbcatch.tools.sweep_report import write_report

REPS = 500


def test_iqm_is_the_mean_of_the_middle_half_and_the_median_of_the_runs():
    (est,) = rliable_stats.interval_estimates({"a": [0, 1, 2, 3, 100]}, reps=REPS).values()
    assert est["n"] == 5 and est["iqm"] == pytest.approx(2.0)  # int(5/4) = 1 cut at each end: (1+2+3)/3
    assert est["median"] == 2.0  # the mean would be 21.2
    assert est["iqm_low"] <= 2.0 <= est["iqm_high"] and est["median_low"] <= 2.0 <= est["median_high"]


def test_two_seeds_interval_is_min_to_max():
    # a resample of {1, 3} has IQM (= mean) 1, 2 or 3 with chances 1/4, 1/2, 1/4: percentiles 2.5 and 97.5
    (est,) = rliable_stats.interval_estimates({"a": [1.0, 3.0]}, reps=REPS).values()
    assert (est["iqm"], est["iqm_low"], est["iqm_high"]) == (2.0, 1.0, 3.0)
    assert (est["median"], est["median_low"], est["median_high"]) == (2.0, 1.0, 3.0)


def test_four_seeds_interval_reaches_the_extremes_each_with_chance_13_in_256():
    # IQM of 4 sorted resampled runs = mean of the 2nd and 3rd; it is 1 iff >= 3 of the 4 draws are 1:
    # 4 (1/4)^3 (3/4) + (1/4)^4 = 13/256 = 5.1% > 2.5%, so the lower bound is 1; the upper 10 likewise
    (est,) = rliable_stats.interval_estimates({"a": [1, 2, 3, 10]}, reps=REPS).values()
    assert (est["iqm"], est["iqm_low"], est["iqm_high"]) == (2.5, 1.0, 10.0)


def test_estimates_are_reproducible_and_leave_numpys_generator_alone():
    np.random.seed(123)
    expected = np.random.rand()
    np.random.seed(123)
    first = rliable_stats.interval_estimates({"a": [0.3, 1.7, 2.2, 5.0, 9.1, 4.4]}, reps=300)
    assert np.random.rand() == expected  # the global state was restored
    assert rliable_stats.interval_estimates({"a": [0.3, 1.7, 2.2, 5.0, 9.1, 4.4]}, reps=300) == first
    assert rliable_stats.interval_estimates({"empty": [], "b": [1.0]}, reps=100).keys() == {"b"}


def test_probability_of_improvement_counts_pairs_and_halves_ties():
    assert rliable_stats.probability_of_improvement([3, 4], [1, 2], reps=300) == (1.0, 1.0, 1.0)
    # pairs (1,2) (1,2) (3,2) (3,2): 2 of 4 above
    p, low, high = rliable_stats.probability_of_improvement([1, 3], [2, 2], reps=300)
    assert (p, low, high) == (0.5, 0.0, 1.0)  # resamples of X: {1,1} -> 0, {1,3} -> 1/2, {3,3} -> 1
    # ties count 1/2: (2,2) (2,1) (5,2) (5,1) -> (0.5 + 1 + 1 + 1) / 4
    assert rliable_stats.probability_of_improvement([2, 5], [2, 1], reps=100)[0] == pytest.approx(0.875)
    assert rliable_stats.probability_of_improvement([2, 2], [2, 2], reps=100)[0] == 0.5


def test_performance_profile_is_the_fraction_of_runs_strictly_above_tau():
    taus = np.array([0.0, 2.5, 4.0])
    profiles, bands = rliable_stats.performance_profiles({"a": [1, 2, 3, 4], "b": [5, 5]}, taus, reps=200)
    assert profiles["a"].tolist() == [1.0, 0.5, 0.0] and profiles["b"].tolist() == [1.0, 1.0, 1.0]
    assert bands["a"].shape == (2, 3) and (bands["a"][0] <= profiles["a"]).all() and (bands["b"] == 1.0).all()


def test_iqm_curve_trims_each_point():
    curves = np.array([[0, 0], [1, 10], [2, 20], [100, 30]], dtype=float)  # 4 seeds, 2 points
    iqm, low, high = rliable_stats.iqm_curve(curves, reps=200)
    assert iqm.tolist() == [1.5, 15.0] and (low <= iqm).all() and (iqm <= high).all()


def fake_sweep(root, scores: dict[str, list[float]]):
    """Job folders as a Hydra multirun writes them: .hydra/overrides.yaml and eval.json."""
    job = 0
    for config, values in scores.items():
        for seed, score in enumerate(values):
            folder = root / f"{job}_{config},seed={seed}"
            (folder / ".hydra").mkdir(parents=True)
            (folder / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(["+sweep=tiny", config, f"seed={seed}"]))
            history = [{"step": s, "train_seconds": s / 100, "return_mean": score * s / 200} for s in (0, 100, 200)]
            (folder / "eval.json").write_text(json.dumps({"return_mean": score, "catch_rate": None, "sps": 100.0,
                                                         "steps_to_threshold": None, "history": history}))
            job += 1


def test_sweep_report_gives_iqm_median_and_improvement_over_the_best(tmp_path):
    fake_sweep(tmp_path, {"agent.lr=0.001": [1, 2, 3, 10], "agent.lr=0.0005": [0, 1, 1, 2]})
    report = write_report(tmp_path, reps=REPS)
    rows = {r["config"]: r for r in report["rows"]}
    good, bad = rows["agent.lr=0.001"], rows["agent.lr=0.0005"]
    assert (good["score_iqm"], good["score_iqm_low"], good["score_iqm_high"]) == (2.5, 1.0, 10.0)
    assert bad["score_iqm"] == 1.0 and bad["score_median"] == 1.0
    assert good["best"] and report["best"] == "+sweep=tiny agent.lr=0.001"
    # P(good > bad) over the 16 pairs: 1 beats 0 (1 pair) and ties two 1s (2 halves); 2, 3, 10 beat 0,1,1
    # and 2 ties one 2 ... counted: (1 + 1) + (3 + 0.5) + 4 + 4 = 13.5 of 16
    assert bad["p_best_over"] == pytest.approx(13.5 / 16) and good["p_best_over"] is None
    assert bad["p_best_over_low"] <= 13.5 / 16 <= bad["p_best_over_high"]
    text = (tmp_path / "sweep_report.md").read_text()
    assert "| `agent.lr=0.001` | 4 |  | 2.5 [1, 10] | 2.5 [1, 10] | best |" in text
    for name in ("sweep_report.csv", "sweep_curves.png", "sweep_profiles.png"):
        assert (tmp_path / name).stat().st_size > 300


def test_our_iqm_and_improvement_give_rliables_numbers_and_intervals():
    """The statistics evaluated on every resample are NumPy versions of rliable's scipy-based ones:
    the same values on random scores with ties, and so the same bootstrap intervals."""
    from rliable import library as rly
    from rliable import metrics

    rng = np.random.default_rng(0)
    for n_x, n_y in ((1, 1), (2, 3), (5, 5), (7, 4), (12, 9)):
        x = rng.integers(0, 6, size=(n_x, 1)).astype(float)  # few values: many ties
        y = rng.integers(0, 6, size=(n_y, 1)).astype(float)
        assert rliable_stats.iqm(x) == pytest.approx(metrics.aggregate_iqm(x), abs=1e-12)
        assert rliable_stats.improvement(x, y) == pytest.approx(metrics.probability_of_improvement(x, y), abs=1e-12)
    scores = {"a": list(rng.normal(size=6)), "b": list(rng.normal(1.0, 2.0, size=9))}
    ours = rliable_stats.interval_estimates(scores, reps=300, seed=5)
    with rliable_stats.seeded(5):
        points, intervals = rly.get_interval_estimates(
            {k: np.reshape(v, (-1, 1)) for k, v in scores.items()},
            lambda r: np.array([metrics.aggregate_iqm(r), np.median(r)]), reps=300)
    for key in scores:
        assert (ours[key]["iqm"], ours[key]["iqm_low"], ours[key]["iqm_high"]) == pytest.approx(
            (points[key][0], intervals[key][0, 0], intervals[key][1, 0]), abs=1e-12)
    p = rliable_stats.probability_of_improvement(scores["b"], scores["a"], reps=300, seed=5)
    with rliable_stats.seeded(5):
        points, intervals = rly.get_interval_estimates(
            {"x_over_y": [np.reshape(scores["b"], (-1, 1)), np.reshape(scores["a"], (-1, 1))]},
            lambda a, b: np.array([metrics.probability_of_improvement(a, b)]), reps=300)
    assert p == pytest.approx((points["x_over_y"][0], intervals["x_over_y"][0, 0], intervals["x_over_y"][1, 0]),
                              abs=1e-12)
