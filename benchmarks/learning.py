"""Learning checks of the DQN issue, as a benchmark (minutes, not a unit test):

    ./dev benchmarks/learning.py cartpole        # DQN on CartPole-v1, seeds 0 1 2, 50k steps each
    ./dev benchmarks/learning.py level1          # the main job (python train.py), seeds 0 1 2
    ./dev benchmarks/learning.py level1 --seeds 0

Prints one row per seed (final greedy evaluation, steps to threshold, wall-clock) and whether the
issue's bar is met: CartPole mean >= 475 within 50,000 env steps in at least 2 of 3 seeds;
level 1 catch rate >= 90% within 15 minutes.  Run directories go to outputs/learning/.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

from omegaconf import open_dict

from orbcatch.config.compose import compose_config
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
CHECKS = {
    "cartpole": (["experiment=cartpole_dqn"], "return_mean", 475.0),
    "level1": ([], "catch_rate", 0.9),
}


def main() -> None:
    parser = argparse.ArgumentParser(description="DQN learning checks")
    parser.add_argument("check", choices=sorted(CHECKS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("overrides", nargs="*", help="extra Hydra overrides")
    args = parser.parse_args()
    overrides, key, bar = CHECKS[args.check]
    stamp = time.strftime("%Y-%m-%d_%H-%M-%S")
    print(f"machine: {platform.machine()}, {__import__('os').cpu_count()} cores; check {args.check}: "
          f"final {key} >= {bar}\n")
    print(f"| seed | final {key} | game score | steps to threshold | env steps | wall s | SPS |")
    print("|---|---|---|---|---|---|---|")
    passed = 0
    for seed in args.seeds:
        cfg = compose_config(overrides + [f"seed={seed}", "progress=false"] + args.overrides)
        run_dir = ROOT / "outputs" / "learning" / f"{stamp}_{args.check}_seed{seed}"
        with open_dict(cfg):
            cfg.run_dir = str(run_dir)
        train(cfg)
        r = json.loads((run_dir / "eval.json").read_text())
        passed += r[key] >= bar
        print(f"| {seed} | {r[key]:.3f} | {r['return_mean']:.2f} | {r['steps_to_threshold']} | "
              f"{r['env_steps']:,} | {r['wall_seconds']:.0f} | {r['sps']:.0f} |", flush=True)
    print(f"\n{passed} of {len(args.seeds)} seeds reach {key} >= {bar}")


if __name__ == "__main__":
    main()
