"""The crawler and the car over seeds, through the front door (``run_robot``), one run dir each.

    taskset -c 1 .venv/bin/python benchmarks/robot_worlds.py --seeds 0 1 2
    taskset -c 1 .venv/bin/python benchmarks/robot_worlds.py --only car --seeds 0 1 --car-scenarios 24 --noise pegasus
    taskset -c 1 .venv/bin/python benchmarks/robot_worlds.py --only crawler --crawler-episodes 60

crawler: tabular Q-learning (20 episodes x 100 moves) vs the hand-written gait, cm per move on 5
held-out start states.  car: the 6-parameter steering policy by random hill climbing (40
evaluations x 8 forests) on PEGASUS scenarios and on fresh forests, vs the hand-written policy,
on 20 held-out forests (distance and time to collision, runs end at 10 s).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from orbcatch.robots.runner import run_robot

CONF = Path(__file__).resolve().parents[1] / "conf"


def cfg(env: str, agent: str, seed: int, eval_episodes: int, **agent_overrides) -> OmegaConf:
    a = OmegaConf.load(CONF / "agent" / f"{agent}.yaml")
    for k, v in agent_overrides.items():
        a[k] = v
    return OmegaConf.create({"seed": seed, "env": OmegaConf.load(CONF / "env" / f"{env}.yaml"), "agent": a,
                             "eval": {"episodes": eval_episodes, "seed": 1_000_000, "video": False}})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--only", choices=["crawler", "car"], default=None)
    parser.add_argument("--crawler-episodes", type=int, default=20)
    parser.add_argument("--car-scenarios", type=int, default=8)
    parser.add_argument("--noise", nargs="+", default=["pegasus", "fresh"])
    parser.add_argument("--out", default="outputs/robot_worlds")
    args = parser.parse_args()
    out, rows = Path(args.out), []
    for seed in args.seeds:
        if args.only in (None, "crawler"):
            r = run_robot(cfg("robot_crawler", "robot_crawler_q_learning", seed, 5, episodes=args.crawler_episodes),
                          out / f"crawler{args.crawler_episodes}_{seed}")
            rows.append({"world": "crawler", "seed": seed, "q_learning": r["return_mean"],
                         "hand_written": r["hand_written_gait"]})
        if args.only in (None, "car"):
            for noise in args.noise:
                r = run_robot(cfg("robot_car", "robot_pegasus_steering", seed, 20, noise=noise, scenarios=args.car_scenarios),
                              out / f"car{args.car_scenarios}_{noise}_{seed}")
                rows.append({"world": "car", "seed": seed, "noise": noise, **{f"{k}_{m}": v for k, run in r["runs"].items()
                                                                               for m, v in run.items()},
                             "depth_r2": r["depth_regression"]["r2_log_depth"]})
        print(json.dumps(rows[-1]), flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"summary_{args.only or 'all'}.json").write_text(json.dumps(rows, indent=1))
    for world in ("crawler", "car"):
        mine = [r for r in rows if r["world"] == world]
        if mine:
            keys = [k for k in mine[0] if k not in ("world", "seed", "noise")]
            for noise in dict.fromkeys(r.get("noise") for r in mine):
                sel = [r for r in mine if r.get("noise") == noise]
                print(world, noise or "", {k: round(float(np.mean([r[k] for r in sel])), 3) for k in keys})


if __name__ == "__main__":
    main()
