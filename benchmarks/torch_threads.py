"""``torch_threads`` for single runs: env steps per second of the real command at 0 (torch's default:
every core), 1 and 2 threads, in both orders.

    python -m benchmarks.torch_threads                       # experiment=quick and a 10k-step main-job slice
    python -m benchmarks.torch_threads --jobs quick --threads 0 1 2

Run it WITHOUT ``taskset``: with one core allowed, 2 threads cannot be what they are for.  Each run is
``python train.py <job> torch_threads=T`` in its own process (no GIF, no periodic checkpoints);
``eval.json``'s ``sps`` counts training only (evaluations left out), and the process's wall-clock
(imports and evaluations included) is what a user waits.  The orders ``0 1 2`` then ``2 1 0`` put
each setting early and late, so a change of the machine's load between runs shows as a
difference between the two orders.  The load average (1 minute) is printed before each run.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["progress=false", "eval.video=false", "checkpoint.every_steps=0"]
JOBS = {
    "quick": ["experiment=quick"],  # the README's smoke run: 2,000 pixel steps
    # the main job (python train.py), 10k env steps: 8k of learning after learning_starts 2k, one final evaluation
    "main_10k": ["total_steps=10000", "eval.every_steps=0", "eval.episodes=2"],
    # the same with 2 and 4 envs stepped in lockstep (SyncVectorEnv) and acted on in one batch
    "main_10k_envs2": ["total_steps=10000", "eval.every_steps=0", "eval.episodes=2", "num_envs=2"],
    "main_10k_envs4": ["total_steps=10000", "eval.every_steps=0", "eval.episodes=2", "num_envs=4"],
    # the slice is under auto's minimum length: the split (two processes), turned on by hand
    "main_10k_split": ["total_steps=10000", "eval.every_steps=0", "eval.episodes=2", "agent.actor_learner=true"],
    "main_10k_split_envs4": ["total_steps=10000", "eval.every_steps=0", "eval.episodes=2", "agent.actor_learner=true",
                             "num_envs=4"],
}


def run(job: str, threads: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        load = os.getloadavg()[0]
        before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        done = subprocess.run([sys.executable, "train.py", *JOBS[job], *COMMON, f"torch_threads={threads}",
                               f"run_dir={tmp}/run", f"hydra.run.dir={tmp}/run"], cwd=ROOT, capture_output=True, text=True)
        wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
        if done.returncode != 0:
            raise RuntimeError(f"{job} torch_threads={threads} failed:\n{done.stderr[-3000:]}")
        result = json.loads(Path(tmp, "run", "eval.json").read_text())
    return {"job": job, "threads": threads, "sps": result["sps"], "train_seconds": result["train_seconds"],
            "process_wall": wall, "process_cpu": (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime),
            "load_before": load, "load_after": os.getloadavg()[0]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", nargs="+", choices=list(JOBS), default=list(JOBS))
    parser.add_argument("--threads", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--orders", type=int, choices=[1, 2], default=2, help="1: the given order only")
    args = parser.parse_args()
    print(f"{os.cpu_count()} logical cores, affinity {sorted(os.sched_getaffinity(0))}", flush=True)
    rows = []
    for job in args.jobs:
        for order in [args.threads, args.threads[::-1]][:args.orders]:
            for threads in order:
                r = run(job, threads)
                rows.append(r)
                print(f"  {job:9s} torch_threads={threads}: {r['sps']:6.1f} env steps/s (training), "
                      f"{r['train_seconds']:6.1f} s training, {r['process_wall']:6.1f} s process wall, "
                      f"{r['process_cpu']:6.1f} s CPU; load {r['load_before']:.1f} -> {r['load_after']:.1f}", flush=True)
    print("\n| job | torch_threads | env steps/s (training), run by run | process wall s | process CPU s | load average |")
    print("|---|---|---|---|---|---|")
    for job in args.jobs:
        for threads in args.threads:
            rs = [r for r in rows if r["job"] == job and r["threads"] == threads]
            cells = [", ".join(f"{r[key]:.{d}f}" for r in rs)
                     for key, d in (("sps", 0), ("process_wall", 0), ("process_cpu", 0), ("load_before", 1))]
            print(f"| {job} | {threads} | {' | '.join(cells)} |")


if __name__ == "__main__":
    main()
