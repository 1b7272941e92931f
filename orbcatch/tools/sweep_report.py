"""Sweep reports: a multirun folder -> a table, learning curves and the best override line.

    python -m orbcatch.tools.sweep_report multirun/2026-12-14/17-00-00 [--metric return_mean]

Each job folder holds ``.hydra/overrides.yaml`` (its overrides) and, when it finished,
``eval.json``.  Jobs are grouped into *configurations* by their overrides without
``seed``; per configuration the report gives the median and the 95% interval of the mean
(Student's t, ``mean +- t_{0.975, n-1} s / sqrt(n)``) of the final evaluation score (the
unshaped game score), the median steps to threshold and SPS, and the failed jobs.  Writes
``sweep_report.md``, ``sweep_report.csv`` and ``sweep_curves.png`` into the folder.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from orbcatch.tools.report import fmt, plot_curves, t975, write_csv

COLUMNS = ["config", "seeds", "failed", "score_median", "score_mean", "score_ci_low", "score_ci_high",
           "catch_rate_median", "steps_to_threshold_median", "reached", "sps_median"]


class SweepReportError(ValueError):
    pass


def collect(sweep_dir: Path) -> list[dict[str, Any]]:
    """One record per job: its configuration, seed, status and eval.json (if it finished)."""
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise SweepReportError(f"sweep folder {str(sweep_dir)!r} does not exist; allowed: a Hydra multirun folder")
    jobs, files = [], sorted(sweep_dir.glob("*/.hydra/overrides.yaml"))
    all_overrides = [yaml.safe_load(f.read_text()) or [] for f in files]
    shared = set.intersection(*(set(o) for o in all_overrides)) if all_overrides else set()
    for overrides_file, overrides in zip(files, all_overrides):
        job_dir = overrides_file.parent.parent
        config = [o for o in overrides if o not in shared and o.split("=", 1)[0] != "seed"]
        seed = next((o.split("=", 1)[1] for o in overrides if o.split("=", 1)[0] == "seed"), "?")
        result_file = job_dir / "eval.json"
        result = json.loads(result_file.read_text()) if result_file.is_file() else None
        base = [o for o in overrides if o in shared and o.split("=", 1)[0] not in ("seed", "hydra.sweep.dir")]
        jobs.append({"job": job_dir.name, "config": " ".join(config) or "(defaults)", "seed": seed,
                     "base": " ".join(base),
                     "status": "ok" if result else "failed", "result": result})
    if not jobs:
        raise SweepReportError(f"no runs in {str(sweep_dir)!r} (no */.hydra/overrides.yaml); allowed: the "
                               "folder a `python train.py -m ...` sweep wrote, e.g. multirun/<date>/<time>")
    return jobs


def summarize(jobs: list[dict[str, Any]], metric: str = "return_mean") -> list[dict[str, Any]]:
    rows = []
    for config in dict.fromkeys(j["config"] for j in jobs):
        mine = [j for j in jobs if j["config"] == config]
        done = [j["result"] for j in mine if j["result"]]
        scores = np.array([r[metric] for r in done], dtype=float)
        n = len(scores)
        mean = float(scores.mean()) if n else None
        half = t975(n - 1) * float(scores.std(ddof=1)) / math.sqrt(n) if n > 1 else 0.0
        steps = [r["steps_to_threshold"] for r in done if r.get("steps_to_threshold") is not None]
        rates = [r["catch_rate"] for r in done if r.get("catch_rate") is not None]
        rows.append({
            "config": config, "seeds": len(mine), "failed": len(mine) - n,
            "score_median": float(np.median(scores)) if n else None, "score_mean": mean,
            "score_ci_low": None if mean is None else mean - half,
            "score_ci_high": None if mean is None else mean + half,
            "catch_rate_median": float(np.median(rates)) if rates else None,
            "steps_to_threshold_median": float(np.median(steps)) if steps else None,
            "reached": f"{len(steps)}/{len(mine)}",
            "sps_median": float(np.median([r["sps"] for r in done])) if n else None,
        })
    return rows


def markdown(rows: list[dict[str, Any]], metric: str) -> str:
    lines = [f"| configuration | seeds | failed | {metric}: median | mean [95% interval] | catch rate | "
             "steps to threshold (reached) | SPS |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        interval = "-" if r["score_mean"] is None else \
            f"{fmt(r['score_mean'])} [{fmt(r['score_ci_low'])}, {fmt(r['score_ci_high'])}]"
        lines.append(f"| `{r['config']}` | {r['seeds']} | {r['failed'] or ''} | {fmt(r['score_median'])} | "
                     f"{interval} | {fmt(r['catch_rate_median'])} | {fmt(r['steps_to_threshold_median'])} "
                     f"({r['reached']}) | {fmt(r['sps_median'])} |")
    return "\n".join(lines)


def best_override(rows: list[dict[str, Any]]) -> str | None:
    ranked = [r for r in rows if r["score_median"] is not None]
    return max(ranked, key=lambda r: r["score_median"])["config"] if ranked else None


def write_report(sweep_dir: Path, metric: str = "return_mean") -> dict[str, Any]:
    sweep_dir = Path(sweep_dir)
    jobs = collect(sweep_dir)
    rows = summarize(jobs, metric)
    best = best_override(rows)
    if best is not None:
        base = jobs[0]["base"]
        best = f"{base} {best}".strip() if best != "(defaults)" else base
    table = markdown(rows, metric)
    failed = [j["job"] for j in jobs if j["status"] == "failed"]
    text = [f"# Sweep report: {sweep_dir}", "", table, ""]
    if failed:
        text += [f"Failed jobs (no eval.json): {', '.join(failed)}", ""]
    text += [f"Best configuration (median {metric}): `python train.py {best}`" if best else "No job finished.", ""]
    (sweep_dir / "sweep_report.md").write_text("\n".join(text))
    write_csv(rows, sweep_dir / "sweep_report.csv", COLUMNS)
    curves = [{"agent": j["config"], "history": j["result"]["history"]} for j in jobs if j["result"]]
    if curves:
        plot_curves(curves, sweep_dir / "sweep_curves.png", title=f"{sweep_dir.name}: evaluation score, "
                    "mean and 95% interval over seeds")
    return {"rows": rows, "best": best, "failed": failed, "table": table}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m orbcatch.tools.sweep_report", description=__doc__.split("\n")[0])
    parser.add_argument("sweep_dir", type=Path)
    parser.add_argument("--metric", default="return_mean", choices=["return_mean", "catch_rate"])
    args = parser.parse_args(argv)
    try:
        report = write_report(args.sweep_dir, args.metric)
    except SweepReportError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    print(report["table"])
    if report["failed"]:
        print(f"\nfailed jobs: {', '.join(report['failed'])}")
    if report["best"]:
        print(f"\nbest configuration: python train.py {report['best']}")
    print(f"\nwrote {args.sweep_dir / 'sweep_report.md'}, sweep_report.csv, sweep_curves.png")


if __name__ == "__main__":
    main()
