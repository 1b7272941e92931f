"""PEGASUS vs fresh noise on the learned helicopter model, then flown in the true world.

Per seed: the pilot's data (120 s) -> the LWLR model; each optimiser (finite-difference ascent,
random hill climbing) searches the six hover gains for the same budget of policy evaluations
(10 model rollouts of 3 s each), once on fixed PEGASUS scenarios and once on fresh noise at
every evaluation.  Each found controller is scored on 30 held-out model scenarios and on 10
flights of 10 s in the true (pymunk) world; the pilot flies the same 10.

    taskset -c 1 .venv/bin/python benchmarks/robot_pegasus.py --seeds 0 1 2 --budget 130
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from orbcatch.robots.hover_control import GAIN_HIGH, PILOT_GAINS, fly, pilot_data, position_error
from orbcatch.robots.hover_search import held_out_value, model_rollout, search
from orbcatch.robots.lwlr import LearnedHelicopter

WIND, HORIZON, M, FLIGHTS = 3.0, 150, 10, 10


def true_world(gains: np.ndarray, noise: float = 0.0) -> dict[str, float]:
    flights = [fly(gains, 50_000 + i, 500, WIND, noise) for i in range(FLIGHTS)]
    return {"position_error_m": float(np.mean([position_error(f["states"]) for f in flights])),
            "return": float(np.mean([f["rewards"].sum() for f in flights])),
            "crashes": int(sum(bool(f["crashed"]) for f in flights))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--budget", type=int, default=130)
    parser.add_argument("--json", default="outputs/robot_pegasus.json")
    args = parser.parse_args()
    rows: list[dict] = []
    for seed in args.seeds:
        S, A, S2 = pilot_data(120, WIND, 0.2, seed)
        model = LearnedHelicopter(S, A, S2, seed=seed)
        rollout = model_rollout(model, HORIZON)
        for name, gains, noise in (("pilot", PILOT_GAINS, 0.2), ("pilot_without_noise", PILOT_GAINS, 0.0)):
            rows.append({"seed": seed, "method": name, "model_value": held_out_value(rollout, gains / GAIN_HIGH, 30,
                                                                                     HORIZON, seed),
                         **true_world(gains, noise)})
        for optimiser in ("finite_difference", "hill_climbing"):
            for noise in ("pegasus", "fresh"):
                start = time.perf_counter()
                u, path = search(rollout, optimiser, noise, M, args.budget, HORIZON, seed, PILOT_GAINS / GAIN_HIGH)
                row = {"seed": seed, "method": f"{optimiser}/{noise}", "evaluations": path[-1][0],
                       "model_value": held_out_value(rollout, u, 30, HORIZON, seed), **true_world(u * GAIN_HIGH),
                       "gains": (u * GAIN_HIGH).round(4).tolist(), "seconds": time.perf_counter() - start}
                rows.append(row)
                print(json.dumps({k: v for k, v in row.items() if k != "gains"}), flush=True)
    summary = {}
    for method in dict.fromkeys(r["method"] for r in rows):
        mine = [r for r in rows if r["method"] == method]
        summary[method] = {k: [r[k] for r in mine] for k in ("model_value", "position_error_m", "return", "crashes")}
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps({"budget": args.budget, "seeds": args.seeds, "rows": rows,
                                           "summary": summary}, indent=1))
    print(f"\n{'method':32s} {'model value (held out)':>24s} {'true RMS error (m)':>20s} {'true return':>12s}")
    for method, s in summary.items():
        print(f"{method:32s} {np.mean(s['model_value']):24.2f} {np.mean(s['position_error_m']):20.3f} "
              f"{np.mean(s['return']):12.2f}   per seed: {np.round(s['position_error_m'], 3).tolist()}")


if __name__ == "__main__":
    main()
