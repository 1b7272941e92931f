"""Time to a trained agent: wall-clock and env steps until the greedy evaluation reaches the threshold.

    taskset -c 1 python -m benchmarks.time_to_threshold --seeds 0 1 2                  # CartPole: ours, SB3
    taskset -c 1 python -m benchmarks.time_to_threshold --variants sb3 sb3_envs4 --seeds 0   # SB3 tuned
    taskset -c 1 python -m benchmarks.time_to_threshold --task level1 --seeds 0 --variants ours sb3
    python -m benchmarks.time_to_threshold --report-only --out outputs/benchmark/time_to_threshold_cartpole

Each run is the user's command, ``python train.py <preset> seed=S`` in its own process (one torch
thread, no GIF, no periodic checkpoints), the variants of one seed back to back (seed-major order:
a busy spell of a shared machine hits them alike).  The threshold is the env's own
(``env.threshold``: CartPole a greedy mean of 475 over the evaluation's episodes, OrbCatch a 90%
catch rate) under the one evaluation protocol of every agent; ``eval.json`` gives the first
evaluation that reached it (``steps_to_threshold``) and, in its ``history``, the run's wall-clock
there (``wall_seconds``, evaluations included) and its training seconds (``train_seconds``,
evaluations left out).  A run that never reaches it counts with its whole budget (a lower bound,
marked).  Cross-seed figures: IQM with 95% stratified-bootstrap intervals (rliable,
``orbcatch/tools/rliable_stats.py``).  Writes ``runs.jsonl`` (a line per run; a rerun with the same
``--out`` keeps finished runs) and ``results.md`` into ``--out``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from orbcatch.tools import rliable_stats

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["progress=false", "torch_threads=1", "eval.video=false", "checkpoint.every_steps=0"]
TASKS: dict[str, dict[str, Any]] = {
    # the zoo's tuned CartPole settings (conf/experiment/cartpole_dqn.yaml, [256, 256]), evaluated
    # every 2,500 env steps (10 greedy episodes) as the agent benchmark does
    "cartpole": {"overrides": ["experiment=cartpole_dqn", "eval.every_steps=2500"], "key": "return_mean"},
    # the main job (python train.py: Double DQN, 3-step returns, small_cnn, 64x64x4), 10 episodes every 10k
    "level1": {"overrides": [], "key": "catch_rate"},
}
SB3_MAINJOB = ["agent=sb3_dqn", "agent.lr=5e-4", "agent.n_step=3", "agent.learning_starts=2000"]
VARIANTS: dict[str, list[str]] = {
    "ours": ["agent.actor_learner=false"],  # one process (the main job's agent would split on >= 2 cores)
    "sb3": ["agent=sb3_dqn"],  # SB3's DQN on the same env pipeline, keys and evaluation (the adapter)
    # SB3 as a user would tune it: 4 envs in its DummyVecEnv (train_freq 256 env steps = 64 vector
    # steps, the same updates per env step), a batched predict per vector step
    "sb3_envs4": ["agent=sb3_dqn", "num_envs=4"],
    "ours_envs4": ["num_envs=4", "agent.actor_learner=false"],
    # SB3 with the main job's settings where SB3 has them (conf/agent/dqn_pixels.yaml; it has no
    # Double DQN): agent=sb3_dqn alone starts from dqn.yaml's (lr 2.5e-4, 1-step, learning from 5k)
    "sb3_mainjob": SB3_MAINJOB,
    # the same with SB3's one way to use the second core: two torch threads (after COMMON's 1)
    "sb3_mainjob_t2": [*SB3_MAINJOB, "torch_threads=2"],
    # both cores: acting and learning in two processes (orbcatch/dqn/actor_learner.py), one thread each
    "ours_split": ["agent.actor_learner=true"],
    # the split with the actor stepping 4 envs (one batched forward for them; train_freq counts env
    # steps, so the updates per env step stay the same)
    "ours_split_envs4": ["agent.actor_learner=true", "num_envs=4"],
    # the split deciding every 2 frames instead of 4 (what took ladder levels 2 and 3 to 0.9 of the
    # expert): the same agent-step schedule and updates per agent step, half the frames per step
    "ours_split_fs2": ["agent.actor_learner=true", "preprocess.frame_skip=2"],
    # half the updates per env step (an update every 8 env steps): the split is bound by its
    # learner, so this is what would make it faster per env step, if it learns as well per env step
    "ours_tf8": ["agent.actor_learner=false", "agent.train_freq=8"],
    "ours_split_tf8": ["agent.actor_learner=true", "agent.train_freq=8"],
    # SB3 given the same lever (its updates are the same share of its time)
    "sb3_mainjob_t2_tf8": [*SB3_MAINJOB, "torch_threads=2", "agent.train_freq=8"],
}


def run_overrides(task: str, variant: str, seed: int, extra: list[str], run_dir: Path) -> list[str]:
    """The run's ``train.py`` overrides: the task's, COMMON, then the variant's (a variant may
    change a COMMON key: the last value wins), then ``--set``'s."""
    return [*TASKS[task]["overrides"], *COMMON, *VARIANTS[variant], *extra, f"seed={seed}", f"run_dir={run_dir}",
            f"hydra.run.dir={run_dir}"]


def run_one(out: Path, task: str, variant: str, seed: int, extra: list[str]) -> dict[str, Any]:
    run_dir = out / "runs" / f"{task}_{variant}_seed{seed}"
    overrides = run_overrides(task, variant, seed, extra, run_dir)
    before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    done = subprocess.run([sys.executable, "train.py", *overrides], cwd=ROOT, capture_output=True, text=True)
    process_wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError(f"{variant} seed {seed} failed:\n{done.stderr[-3000:]}")
    result = json.loads((run_dir / "eval.json").read_text())
    reached = result["steps_to_threshold"]
    at = next((h for h in result["history"] if h["step"] == reached), None) if reached is not None else None
    return {"task": task, "variant": variant, "seed": seed, "overrides": overrides, "extra": extra, "reached": reached is not None,
            "steps_to_threshold": reached if reached is not None else result["env_steps"],
            "train_seconds_to_threshold": at["train_seconds"] if at else result["train_seconds"],
            "wall_seconds_to_threshold": at["wall_seconds"] if at else result["wall_seconds"],
            "env_steps": result["env_steps"], "sps": result["sps"], "final_return_mean": result["return_mean"],
            "final_catch_rate": result.get("catch_rate"), "run_wall_seconds": result["wall_seconds"],
            "process_wall_seconds": process_wall,
            "process_cpu_seconds": (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime),
            "load_average": os.getloadavg()[0], "finished_at": time.strftime("%H:%M:%S", time.gmtime())}


def fmt(stat: dict[str, float], digits: int = 0) -> str:
    return f"{stat['iqm']:,.{digits}f} [{stat['iqm_low']:,.{digits}f}, {stat['iqm_high']:,.{digits}f}]"


def report(rows: list[dict[str, Any]], task: str) -> str:
    variants = [v for v in VARIANTS if any(r["variant"] == v for r in rows)]
    by = {v: [r for r in rows if r["variant"] == v] for v in variants}
    metrics = {m: rliable_stats.interval_estimates({v: [r[m] for r in by[v]] for v in variants})
               for m in ("train_seconds_to_threshold", "wall_seconds_to_threshold", "steps_to_threshold", "sps")}
    lines = [f"Task {task}, threshold {TASKS[task]['key']} >= the env's threshold; IQM [95% stratified-bootstrap CI] "
             "over seeds (rliable); a run that never reached it counts with its whole budget (marked *).", "",
             "| variant | seeds reached | training s to threshold | wall s to threshold (evals incl.) | "
             "env steps to threshold | env steps/s (training) | final score |", "|---|---|---|---|---|---|---|"]
    for v in variants:
        rs = by[v]
        star = "" if all(r["reached"] for r in rs) else " *"
        finals = ", ".join(f"{r['final_return_mean']:.1f}" for r in rs)
        lines.append(f"| {v} | {sum(r['reached'] for r in rs)}/{len(rs)} | {fmt(metrics['train_seconds_to_threshold'][v])}{star} | "
                     f"{fmt(metrics['wall_seconds_to_threshold'][v])}{star} | {fmt(metrics['steps_to_threshold'][v])}{star} | "
                     f"{fmt(metrics['sps'][v])} | {finals} |")
    lines += ["", "Per run:", "", "| variant | seed | reached at (env steps) | training s | wall s | env steps/s | "
              "final score | process wall s | process CPU s | load average |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        mark = "" if r["reached"] else " (not reached)"
        lines.append(f"| {r['variant']} | {r['seed']} | {r['steps_to_threshold']:,}{mark} | {r['train_seconds_to_threshold']:.0f} | "
                     f"{r['wall_seconds_to_threshold']:.0f} | {r['sps']:.0f} | {r['final_return_mean']:.1f} | "
                     f"{r['process_wall_seconds']:.0f} | {r['process_cpu_seconds']:.0f} | {r['load_average']:.1f} |")
    secs, steps = metrics["train_seconds_to_threshold"], metrics["steps_to_threshold"]
    for mine in (v for v in variants if v.startswith("ours")):
        lines.append("")
        for v in (v for v in variants if not v.startswith("ours")):
            lines.append(f"Training time to threshold, IQM {v} / IQM {mine}: **{secs[v]['iqm'] / secs[mine]['iqm']:.2f}x**; "
                         f"env steps to threshold: {steps[v]['iqm'] / steps[mine]['iqm']:.2f}x.")
            pairs = [(a["sps"], b["sps"]) for a in by[mine] for b in by[v] if a["seed"] == b["seed"]]
            if pairs:
                lines.append(f"Per-step speed {mine} / {v}, seed by seed: " + ", ".join(f"{a / b:.2f}x" for a, b in pairs))
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=list(TASKS), default="cartpole")
    parser.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=["ours", "sb3"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--report-only", action="store_true")
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="Hydra overrides for every run")
    args = parser.parse_args()
    out = args.out or ROOT / "outputs" / "benchmark" / f"time_to_threshold_{args.task}"
    out.mkdir(parents=True, exist_ok=True)
    log = out / "runs.jsonl"
    rows = [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    if not args.report_only:
        for seed in args.seeds:
            for variant in args.variants:
                if any(r["variant"] == variant and r["seed"] == seed and r["task"] == args.task
                       and r.get("extra", []) == args.set for r in rows):
                    print(f"  {variant} seed {seed}: kept from {log}", flush=True)
                    continue
                row = run_one(out, args.task, variant, seed, args.set)
                rows.append(row)
                with log.open("a") as f:
                    f.write(json.dumps(row) + "\n")
                print(f"  {variant:10s} seed {seed}: threshold at {row['steps_to_threshold']:,} env steps"
                      f"{'' if row['reached'] else ' (not reached)'}, {row['train_seconds_to_threshold']:.0f} s training, "
                      f"{row['wall_seconds_to_threshold']:.0f} s wall; {row['sps']:.0f} env steps/s; final "
                      f"{row['final_return_mean']:.1f}; load {row['load_average']:.1f}", flush=True)
    rows = [r for r in rows if r["task"] == args.task and r["variant"] in args.variants and r["seed"] in args.seeds
            and r.get("extra", []) == args.set]
    text = report(rows, args.task) + f"\n\nMachine: {os.cpu_count()} logical cores; affinity {sorted(os.sched_getaffinity(0))}; " \
        f"load average at the end {', '.join(f'{x:.1f}' for x in os.getloadavg())}.\n"
    (out / "results.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
