"""Gait search on the pymunk quadruped: Kohl & Stone vs random search, hill climbing, CMA-ES.

Every method gets the same budget of walking trials (evaluations) from the same hand-set gait;
after every iteration its incumbent is scored on held-out trial seeds (not counted in the
budget).  Writes the curve (speed reached vs evaluations, mean and min/max over seeds) and a JSON
of the numbers.

    taskset -c 1 .venv/bin/python benchmarks/robot_gait.py --budget 450 --seeds 0 1 2
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from orbcatch.robots.gait import DEFAULT
from orbcatch.robots.gait_search import WalkingSpeed, held_out_speed, to_physical, to_unit
from orbcatch.robots.policy_search import METHODS

HELD_OUT = [10_000, 10_001, 10_002]


def parse_method(spec: str) -> tuple[str, str, dict[str, float]]:
    """``kohl_stone:eps=0.1,eta=0.2`` -> (label, method, kwargs)."""
    name, _, args = spec.partition(":")
    kwargs = {k: float(v) for k, v in (a.split("=") for a in args.split(",") if a)}
    return spec, name, kwargs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=450)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--methods", nargs="+",
                        default=["kohl_stone", "kohl_stone:eps=0.1,eta=0.2", "random_search", "hill_climbing",
                                 "cma_es"])
    parser.add_argument("--every", type=int, default=45, help="score the incumbents every this many evaluations")
    parser.add_argument("--out", default="docs/images/robot_gait.png")
    parser.add_argument("--json", default="outputs/robot_gait.json")
    args = parser.parse_args()

    marks = list(range(0, args.budget + 1, args.every))
    results: dict[str, dict] = {}
    cache: dict[bytes, float] = {}
    for label, name, kwargs in map(parse_method, args.methods):
        curves, wall = [], []
        for seed in args.seeds:
            rng = np.random.default_rng(seed)
            start = time.perf_counter()
            trace = METHODS[name](WalkingSpeed(rng), to_unit(DEFAULT), args.budget, rng, **kwargs)
            wall.append(time.perf_counter() - start)
            curve = []
            for mark in marks:
                k = max(i for i, e in enumerate(trace.evaluations) if e <= mark) if trace.evaluations[0] <= mark else 0
                x = trace.incumbents[k]
                if x.tobytes() not in cache:
                    cache[x.tobytes()] = held_out_speed(to_physical(x), HELD_OUT)
                curve.append(cache[x.tobytes()])
            curves.append(curve)
            print(f"{label:32s} seed {seed}: {curve[-1]:.3f} m/s after {trace.evaluations[-1]} evaluations "
                  f"({wall[-1]:.0f} s)", flush=True)
        results[label] = {"marks": marks, "curves": curves, "final_mean": float(np.mean([c[-1] for c in curves])),
                          "final": [c[-1] for c in curves], "wall_seconds": wall}
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps({"budget": args.budget, "seeds": args.seeds, "held_out": HELD_OUT,
                                           "start_speed": held_out_speed(DEFAULT, HELD_OUT), "results": results},
                                          indent=1))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for label, r in results.items():
        c = np.array(r["curves"])
        ax.plot(marks, c.mean(0), label=f"{label} ({c[:, -1].mean():.2f})")
        ax.fill_between(marks, c.min(0), c.max(0), alpha=0.15)
    ax.set_xlabel("evaluations (walking trials)")
    ax.set_ylabel("held-out walking speed (m/s)")
    ax.set_title(f"gait search on the pymunk quadruped, {len(args.seeds)} seeds (mean, min-max)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print("wrote", args.out, args.json)


if __name__ == "__main__":
    main()
