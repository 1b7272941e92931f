"""The actor/learner split against loop.py: env steps per second and the learning curve in env steps.

    taskset -c 1 python -m benchmarks.actor_learner --seeds 0 1 2                       # CartPole, 50k steps
    taskset -c 1 python -m benchmarks.actor_learner --task level1 --seeds 0 --total-steps 20000
    python -m benchmarks.actor_learner --report-only --out outputs/benchmark/actor_learner_cartpole

Each run is the user's command, ``python train.py <preset> seed=S [agent.actor_learner=true]``, in
its own process (one torch thread per process, no GIF, no periodic checkpoints), the two modes of
one seed back to back (a busy spell of a shared machine hits both).  ``sps`` is eval.json's (env
steps per training second, evaluations left out); the curve is the greedy evaluation's mean at each
evaluation step (``history``).  Under ``taskset -c 1`` both of the split's processes share one core:
that measures its correctness (the same curve in env steps), not its speed, which needs two free
cores.  Writes ``runs.jsonl`` (a line per run; a rerun with the same ``--out`` keeps finished runs)
into ``--out`` and prints the tables.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["progress=false", "torch_threads=1", "eval.video=false", "checkpoint.every_steps=0"]
TASKS: dict[str, dict[str, Any]] = {
    "cartpole": {"overrides": ["experiment=cartpole_dqn", "eval.every_steps=2500"], "key": "return_mean"},
    "level1": {"overrides": ["eval.every_steps=5000"], "key": "catch_rate"},  # the main job (python train.py)
}
MODES = {"loop": ["agent.actor_learner=false"], "split": ["agent.actor_learner=true"]}


def run_one(out: Path, task: str, mode: str, seed: int, extra: list[str]) -> dict[str, Any]:
    run_dir = out / "runs" / f"{task}_{mode}_seed{seed}"
    overrides = [*TASKS[task]["overrides"], *MODES[mode], *COMMON, *extra, f"seed={seed}", f"run_dir={run_dir}",
                 f"hydra.run.dir={run_dir}", "skip_finished=false"]
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "train.py", *overrides], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"{task} {mode} seed {seed} failed:\n{done.stderr[-3000:]}")
    result = json.loads((run_dir / "eval.json").read_text())
    key = TASKS[task]["key"]
    return {"task": task, "mode": mode, "seed": seed, "extra": extra, "sps": result["sps"], "process_wall": wall,
            "train_seconds": result["train_seconds"], "final": result[key] if result[key] is not None else
            result["return_mean"], "steps_to_threshold": result["steps_to_threshold"],
            "curve": [(h["step"], h.get(key) if h.get(key) is not None else h["return_mean"]) for h in result["history"]],
            "load_average": os.getloadavg()[0]}


def report(rows: list[dict[str, Any]]) -> None:
    print("\n| mode | seed | env steps/s | train s | process wall s | final | steps to threshold | load avg |")
    print("|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: (r["mode"], r["seed"])):
        print(f"| {r['mode']} | {r['seed']} | {r['sps']:.0f} | {r['train_seconds']:.1f} | {r['process_wall']:.1f} | "
              f"{r['final']:.3g} | {r['steps_to_threshold']} | {r['load_average']:.1f} |")
    modes = sorted({r["mode"] for r in rows})
    for mode in modes:
        sps = [r["sps"] for r in rows if r["mode"] == mode]
        print(f"{mode}: env steps/s mean {statistics.mean(sps):.0f} over {len(sps)} run(s)")
    steps = sorted({s for r in rows for s, _ in r["curve"]})
    print("\nlearning curve (greedy evaluation, mean +- sd over seeds):\n")
    print("| env steps | " + " | ".join(modes) + " |")
    print("|---|" + "---|" * len(modes))
    for step in steps:
        cells = []
        for mode in modes:
            vals = [v for r in rows if r["mode"] == mode for s, v in r["curve"] if s == step]
            sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
            cells.append(f"{statistics.mean(vals):.3g} +- {sd:.2g} (n={len(vals)})" if vals else "-")
        print(f"| {step} | " + " | ".join(cells) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=sorted(TASKS), default="cartpole")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--modes", nargs="+", choices=sorted(MODES), default=["loop", "split"])
    parser.add_argument("--total-steps", type=int, default=None)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--report-only", action="store_true")
    parser.add_argument("overrides", nargs="*", help="more train.py overrides, e.g. agent.weight_sync_updates=4")
    args = parser.parse_args()
    out = args.out or ROOT / "outputs" / "benchmark" / f"actor_learner_{args.task}"
    out.mkdir(parents=True, exist_ok=True)
    extra = list(args.overrides) + ([f"total_steps={args.total_steps}"] if args.total_steps else [])
    log = out / "runs.jsonl"
    rows = [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    if not args.report_only:
        for seed in args.seeds:
            for mode in args.modes:
                if any(r["mode"] == mode and r["seed"] == seed and r["extra"] == extra for r in rows):
                    continue
                row = run_one(out, args.task, mode, seed, extra)
                rows.append(row)
                with log.open("a") as f:
                    f.write(json.dumps(row) + "\n")
                print(f"{args.task} {mode} seed {seed}: {row['sps']:.0f} env steps/s, final {row['final']:.3g}, "
                      f"to threshold {row['steps_to_threshold']}", flush=True)
    report([r for r in rows if r["extra"] == extra])


if __name__ == "__main__":
    main()
