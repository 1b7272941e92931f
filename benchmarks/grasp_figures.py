"""The grasping docs' figures and tables: every grasp experiment through the front door, once.

    taskset -c 1 .venv/bin/python benchmarks/grasp_figures.py [--quick] [--out outputs/grasp_figures]

runs, as ``python train.py env=... agent=... seed=0`` would, and copies each run's figure to
docs/images/grasp_<name>.png (and one GIF) unless ``--no-copy``; prints the eval.json numbers as
markdown tables for docs/grasping.md.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

from orbcatch.config.compose import compose_config
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
RUNS = [  # (image stem, env, agent, figure file, extra overrides)
    ("search_mug", "grasp_mug", "grasp_search", "search.png", []),
    ("search_telephone", "grasp_telephone", "grasp_search", "search.png", []),
    ("search_mug_n6", "grasp_mug", "grasp_search", "search.png", ["env.n_xy=6"]),
    ("partition", "grasp_bar", "grasp_partition", "partition.png", []),
    ("self_evaluative", "grasp_box", "grasp_self_evaluative", "self_evaluative.png", []),
    ("cascade", "grasp_box", "grasp_cascade", "cascade.png", []),
]
QUICK = {"grasp_search": ["agent.episodes=60"], "grasp_partition": ["agent.episodes=30", "agent.eval_starts=10"],
         "grasp_self_evaluative": ["agent.episodes=60", "agent.eval_starts=5"],
         "grasp_cascade": ["agent.episodes=20", "agent.eval_starts=5", "agent.compare_exploration=false"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="tiny budgets (a smoke run, not the docs' numbers)")
    parser.add_argument("--out", default="outputs/grasp_figures")
    parser.add_argument("--no-copy", action="store_true")
    parser.add_argument("--only", nargs="*", default=None, help="image stems to run (default: all)")
    args = parser.parse_args()
    for stem, env, agent, figure, extra in RUNS:
        if args.only and stem not in args.only:
            continue
        run_dir = Path(args.out) / stem
        overrides = [f"env={env}", f"agent={agent}", "seed=0", "progress=false", "torch_threads=1",
                     f"run_dir={run_dir}", "skip_finished=false", *extra, *(QUICK[agent] if args.quick else [])]
        start = time.perf_counter()
        train(compose_config(overrides))
        result = json.loads((run_dir / "eval.json").read_text())
        print(f"\n## {stem}: python train.py {' '.join(overrides)}  ({time.perf_counter() - start:.0f} s)")
        print(json.dumps({k: v for k, v in result.items() if k not in ("env", "params")}, indent=1))
        if not args.no_copy:
            shutil.copy(run_dir / figure, ROOT / "docs" / "images" / f"grasp_{stem}.png")
            if stem == "search_mug" and (run_dir / "grasps.gif").is_file():
                shutil.copy(run_dir / "grasps.gif", ROOT / "docs" / "images" / "grasp_search_mug.gif")


if __name__ == "__main__":
    main()
