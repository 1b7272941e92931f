"""Real Hydra multiruns (joblib and submitit_local), a failing job, a resumed sweep, the report."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from orbcatch.tools.sweep_report import SweepReportError, write_report

ROOT = Path(__file__).resolve().parents[1]


def multirun(sweep_dir: Path, *overrides: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "train.py", "-m", "+sweep=tiny", f"hydra.sweep.dir={sweep_dir}",
                           *overrides], cwd=ROOT, capture_output=True, text=True, timeout=600)


def eval_files(sweep_dir: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sweep_dir.glob("*/eval.json")}


def check_report_agrees_with_the_runs(sweep_dir: Path) -> None:
    results = eval_files(sweep_dir)
    assert len(results) == 4
    report = write_report(sweep_dir)
    rows = {r["config"]: r for r in report["rows"]}
    assert set(rows) == {"agent.lr=0.001", "agent.lr=0.0005"}
    for lr, row in rows.items():
        scores = [r["return_mean"] for name, r in results.items() if f"{lr}," in name]
        assert row["seeds"] == 2 and row["failed"] == 0
        assert row["score_median"] == pytest.approx(np.median(scores))
        # two seeds: IQM = mean, and every bootstrap resample's IQM is min, mean or max (1/4, 1/2, 1/4),
        # so the 95% percentile interval is [min, max]
        assert row["score_iqm"] == pytest.approx(np.mean(scores))
        assert (row["score_iqm_low"], row["score_iqm_high"]) == pytest.approx((min(scores), max(scores)))
    assert report["best"].startswith("+sweep=tiny agent.lr=")
    for name in ("sweep_report.md", "sweep_report.csv", "sweep_curves.png", "sweep_profiles.png"):
        assert (sweep_dir / name).stat().st_size > 100


def test_a_2x2_multirun_through_submitit_local_and_its_report_agree_with_the_runs(tmp_path):
    done = multirun(tmp_path, "hydra/launcher=submitit_local")
    assert done.returncode == 0, done.stderr[-2000:]
    check_report_agrees_with_the_runs(tmp_path)


def test_a_failing_joblib_job_is_reported_the_others_kept_then_the_sweep_resumes_to_the_2x2_report(tmp_path):
    done = multirun(tmp_path, "agent.lr=1e-3,-1")  # joblib, the default launcher
    assert done.returncode != 0 and "agent.lr = -1 is out of range" in done.stderr
    results = eval_files(tmp_path)
    assert len(results) == 2 and all("lr=0.001" in name for name in results)
    report = write_report(tmp_path)
    failed = {r["config"]: r["failed"] for r in report["rows"]}
    assert failed == {"agent.lr=0.001": 0, "agent.lr=-1": 2}
    assert sorted(report["failed"]) == ["2_agent.lr=-1,seed=0", "3_agent.lr=-1,seed=1"]
    # resume: the finished jobs are skipped (their eval.json untouched), the fixed ones run
    before = {p: p.stat().st_mtime_ns for p in tmp_path.glob("*/eval.json")}
    again = multirun(tmp_path, "agent.lr=1e-3,5e-4")
    assert again.returncode == 0, again.stderr[-2000:]
    assert "already holds eval.json: skipped" in again.stdout + again.stderr
    assert all(p.stat().st_mtime_ns == t for p, t in before.items())
    for stale in tmp_path.glob("*lr=-1*"):  # the failed jobs' folders: not runs of this grid
        shutil.rmtree(stale)
    check_report_agrees_with_the_runs(tmp_path)  # the 2x2 grid, finished through joblib


def test_unknown_group_value_in_a_grid_is_refused_before_any_job(tmp_path):
    done = multirun(tmp_path, "env=cartpole,level9")
    assert done.returncode != 0 and "Could not find 'env/level9'" in done.stderr
    assert not list(tmp_path.glob("*/eval.json"))


def test_report_of_a_folder_without_runs(tmp_path):
    with pytest.raises(SweepReportError, match="no runs in"):
        write_report(tmp_path)
    cli = subprocess.run([sys.executable, "-m", "orbcatch.tools.sweep_report", str(tmp_path)], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert cli.returncode == 2 and len(cli.stderr.strip().splitlines()) == 1


def test_optuna_study_persists_and_continues(tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    for run, trials in (("a", 2), ("b", 1)):
        done = subprocess.run([sys.executable, "train.py", "-m", "+sweep=optuna_dqn", "experiment=tiny",
                               f"hydra.sweeper.n_trials={trials}", f"hydra.sweeper.storage={storage}",
                               f"hydra.sweep.dir={tmp_path / run}"], cwd=ROOT, capture_output=True, text=True,
                              timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
    import optuna

    study = optuna.load_study(study_name="dqn_cartpole", storage=storage)
    values = [t.value for t in study.trials]
    assert len(values) == 3 and all(v is not None and v > 0 for v in values)
    finished = sorted(json.loads(p.read_text())["return_mean"] for p in tmp_path.glob("*/*/eval.json"))
    assert sorted(values) == pytest.approx(finished)  # the objective is train.py's return value


def test_a_job_whose_overrides_pass_255_bytes_gets_a_bounded_hashed_folder(tmp_path):
    # what an Optuna trial's overrides look like: float parameters with 17 significant digits
    long = [f"agent.{key}={value}" for key, value in (
        ("lr", 0.0012345678901234567), ("gamma", 0.98765432109876543), ("exploration_fraction", 0.12345678901234567),
        ("final_epsilon", 0.012345678901234567), ("adam_eps", 0.00012345678901234567),
        ("max_grad_norm", 9.8765432109876543), ("per_alpha", 0.61234567890123456), ("per_beta0", 0.41234567890123456))]
    assert len(",".join(long)) > 255  # Hydra's plain folder name: OSError [Errno 36] File name too long
    done = multirun(tmp_path, *long, "seed=0")
    assert done.returncode == 0, done.stderr[-2000:]
    (job,) = [p.parent for p in tmp_path.glob("*/eval.json")]
    assert len(job.name.encode()) <= 124 and "~" in job.name and job.name.startswith("0_agent.")
    assert all(o in (job / ".hydra" / "overrides.yaml").read_text() for o in long)  # the full overrides stay
    again = multirun(tmp_path, *long, "seed=0")  # the same overrides: the same folder, skipped
    assert again.returncode == 0 and [p.parent for p in tmp_path.glob("*/eval.json")] == [job]
    assert "already holds eval.json: skipped" in (job / "train.log").read_text()
