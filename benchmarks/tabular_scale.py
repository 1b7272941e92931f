"""How far does classical DP go? Vectorised value iteration on large gridworlds.

Lecture 000, 'Efficiency of DP': "In practice, the classical DP can be applied to problems with a few
million states." This script times ``value_iteration_vectorised`` on the large-gridworld generator
(goal top right, 100 on entering it, gamma 0.9) to theta = 1e-6:

1. the full run on 1000 x 1000 = 1,000,000 states, without slip (K = 1 successor per action) and
   with slip 0.2 (K = 3);
2. a probe of larger worlds: build, time a few sweeps and measure memory, then extrapolate the full
   run from the sweep count of step 1 (with gamma 0.9 the count barely depends on size: values
   farther than ~175 steps from G stay below theta). The probe stops before a world would need more
   than ``--memory-fraction`` of the machine's RAM.

    python benchmarks/tabular_scale.py            # about 1-2 minutes on a 2-core machine
    python benchmarks/tabular_scale.py --full-probe   # also run the probe sizes to convergence
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from orbcatch.tabular.dp_vectorised import value_iteration_vectorised
from orbcatch.tabular.large import large_gridworld


def available_bytes() -> int:
    try:
        with open("/proc/meminfo") as f:
            info = {line.split(":")[0]: int(line.split()[1]) * 1024 for line in f}
        return info.get("MemAvailable", info["MemTotal"])
    except OSError:  # not Linux
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def peak_rss_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # Linux: KiB


def full_run(side: int, slip: float, theta: float) -> dict:
    t0 = time.perf_counter()
    mdp, _ = large_gridworld(side, side, slip=slip, gamma=0.9)
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    result = value_iteration_vectorised(mdp, theta)
    solve = time.perf_counter() - t0
    start = int(np.argmax(mdp.start))
    return {"states": mdp.n_states, "slip": slip, "build_s": build, "solve_s": solve, "sweeps": result.iterations,
            "ms_per_sweep": 1000 * solve / result.iterations, "model_mb": mdp.nbytes() / 2**20,
            "v_goal_neighbour": float(result.values[mdp.info["goal"] - 1]), "v_start": float(result.values[start])}


def probe(side: int, slip: float, sweeps: int) -> dict:
    t0 = time.perf_counter()
    mdp, _ = large_gridworld(side, side, slip=slip, gamma=0.9)
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    value_iteration_vectorised(mdp, 0.0, max_sweeps=sweeps)
    per_sweep = (time.perf_counter() - t0) / sweeps
    return {"states": mdp.n_states, "build_s": build, "ms_per_sweep": 1000 * per_sweep,
            "model_mb": mdp.nbytes() / 2**20}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--side", type=int, default=1000, help="side of the square world of step 1")
    parser.add_argument("--theta", type=float, default=1e-6)
    parser.add_argument("--probe-sides", type=int, nargs="*", default=[2000, 4000, 8000])
    parser.add_argument("--probe-sweeps", type=int, default=3)
    parser.add_argument("--memory-fraction", type=float, default=0.6)
    parser.add_argument("--full-probe", action="store_true", help="run the probe sizes to convergence too")
    args = parser.parse_args()

    print(f"machine: {os.cpu_count()} CPUs, {available_bytes() / 2**30:.1f} GiB available; numpy {np.__version__}")
    print(f"\n1. value iteration to theta = {args.theta:g}, gamma 0.9, {args.side} x {args.side} gridworld")
    sweeps_needed = {}
    for slip in (0.0, 0.2):
        r = full_run(args.side, slip, args.theta)
        sweeps_needed[slip] = r["sweeps"]
        print(f"   slip {slip}: {r['states']:,} states, build {r['build_s']:.2f} s, solve {r['solve_s']:.1f} s "
              f"({r['sweeps']} sweeps, {r['ms_per_sweep']:.0f} ms/sweep), model {r['model_mb']:.0f} MiB, "
              f"V(next to G) = {r['v_goal_neighbour']:.4f}, V(start) = {r['v_start']:.3g}")
    print(f"   peak RSS so far {peak_rss_gb():.2f} GiB")
    ms = probe(args.side, 0.0, args.probe_sweeps)["ms_per_sweep"]
    print(f"   the hard case, a shortest-path world (step reward -1, gamma 1, as the 4x4 slide): value "
          f"iteration needs as many sweeps as the longest path, ~{2 * args.side} here, so "
          f"~{2 * args.side * ms / 1000:.0f} s extrapolated")

    print("\n2. larger worlds: per-sweep cost, memory, extrapolated time to theta")
    bytes_per_state = {}
    for slip in (0.0, 0.2):
        for side in args.probe_sides:
            n = side * side
            if slip in bytes_per_state and n * bytes_per_state[slip] > args.memory_fraction * available_bytes():
                print(f"   slip {slip}: {n:,} states would need ~{n * bytes_per_state[slip] / 2**30:.1f} GiB: "
                      "over the memory limit, stopping")
                break
            rss_before = peak_rss_gb()
            if args.full_probe:
                r = full_run(side, slip, args.theta)
                line = f"solve {r['solve_s']:.1f} s measured ({r['sweeps']} sweeps)"
            else:
                r = probe(side, slip, args.probe_sweeps)
                line = f"~{r['ms_per_sweep'] * sweeps_needed[slip] / 1000:.0f} s extrapolated"
            bytes_per_state[slip] = max(peak_rss_gb() - rss_before, 0.0) * 2**30 / n or 200.0
            bytes_per_state[slip] = max(bytes_per_state[slip], r["model_mb"] * 2**20 / n * 2)
            print(f"   slip {slip}: {n:>12,} states, {r['ms_per_sweep']:7.0f} ms/sweep, model {r['model_mb']:6.0f} MiB, "
                  f"{line}; peak RSS {peak_rss_gb():.1f} GiB")
    print("\n   time limit: states solvable in 60 s ~ 60 s / (ms per sweep per state x sweeps); "
          "memory limit: available RAM / bytes per state (see above)")


if __name__ == "__main__":
    main()
