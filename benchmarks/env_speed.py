"""Environment speed: steps per second of the raw OrbCatch env and of the standard
preprocessing stack, per level and observation type, on one core.

    ./dev bench-env                 # all levels, both obs types, 20k steps each
    ./dev bench-env --steps 5000 --levels 1 5

Raw = ``OrbCatchEnv`` itself (no wrappers).  Stack = ``make_env`` with
RecordEpisodeStatistics, frame skip 2 (MaxAndSkipObservation), gray, resize 84, stack 4
(pixels) -- reported as agent steps/s and as env frames/s (= 2 x agent steps).
Each figure is the median of ``--repeats`` runs; actions are uniform random.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core: no hidden threads in numpy/cv2

import argparse
import platform
import statistics
import time

import numpy as np

from orbcatch.envs import OrbCatchEnv
from orbcatch.envs.preprocessing import make_env

STACK = {"frame_skip": 2, "grayscale": True, "resize": [84, 84], "frame_stack": 4}


def steps_per_second(env, steps: int, seed: int = 0) -> float:
    actions = np.random.default_rng(seed).integers(0, 3, steps).tolist()
    env.reset(seed=seed)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--levels", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    args = parser.parse_args()
    try:
        import cv2

        cv2.setNumThreads(1)
    except ImportError:
        pass
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; median of {args.repeats} x {args.steps} random steps\n")
    print("| level | obs | raw env steps/s | stack agent steps/s | stack env frames/s |")
    print("|---|---|---|---|---|")
    for level in args.levels:
        for obs_type in ("pixels", "state"):
            raw = statistics.median(steps_per_second(OrbCatchEnv(level=level, obs_type=obs_type),
                                                     args.steps, seed=r) for r in range(args.repeats))
            pre = STACK if obs_type == "pixels" else {"frame_skip": 2}
            stack = statistics.median(
                steps_per_second(make_env("orbcatch/OrbCatch-v0", {"level": level, "obs_type": obs_type},
                                          preprocess=pre), args.steps // 2, seed=r)
                for r in range(args.repeats))
            print(f"| {level} | {obs_type} | {raw:,.0f} | {stack:,.0f} | {2 * stack:,.0f} |", flush=True)


if __name__ == "__main__":
    main()
