"""The learned reward's optimal policy, evaluated under the true reward, as a fraction of the expert's
value, against the number of demonstrations: LP IRL, the projection method and MaxEnt IRL on the
lecture gridworlds.

    .venv/bin/python benchmarks/irl_demos.py                 # ~5 min on one busy core
    .venv/bin/python benchmarks/irl_demos.py --seeds 0 1 --demos 1 10 100
    .venv/bin/python benchmarks/irl_demos.py --penalty-sweep   # LP IRL, whole policy known, lambda x margin

Each seed records its own demonstrations (episodes of the optimal policy, seeds 1000 * seed + i);
the value is the exact start value of the learned reward's optimal policy (policy iteration) under
the world's true reward.  Writes docs/images/irl_demos.png and prints markdown tables (mean over
seeds, the worst seed in brackets).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from orbcatch.irl.algorithms import ALGORITHMS
from orbcatch.irl.demonstrations import record
from orbcatch.irl.features import one_hot_features
from orbcatch.irl.planning import optimal_policy
from orbcatch.irl.runner import measure
from orbcatch.tabular.worlds import WORLDS

ROOT = Path(__file__).resolve().parents[1]
WORLD_SETTINGS = {"gridworld_4x3": (0.99, {}), "gridworld_qlearning": (0.9, {})}
METHODS = {  # label: (algorithm, keyword arguments)
    "LP IRL (margin 0.01)": ("lp_irl", {"margin": 0.01}),
    "LP IRL (paper, margin 0)": ("lp_irl", {"margin": 0.0}),
    "projection": ("projection", {}),
    "MaxEnt (2008 backup)": ("maxent", {"horizon": 50}),
    "MaxEnt (causal backup)": ("maxent", {"horizon": 50, "causal": True}),
}


def penalty_sweep() -> None:
    """Ng & Russell's LP with the expert's whole policy known, over the penalty lambda, with and without a margin."""
    from orbcatch.irl.lp_irl import lp_irl
    from orbcatch.irl.planning import start_value

    print("| world | penalty lambda | margin | max abs R | value fraction |")
    print("|---|---|---|---|---|")
    for name, (gamma, kwargs) in WORLD_SETTINGS.items():
        mdp = WORLDS[name](gamma, **kwargs).mdp
        expert = optimal_policy(mdp)
        for margin in (0.0, 0.01):
            for penalty in (0.0, 0.1, 0.5, 1.05):
                reward = lp_irl(mdp.P, expert, gamma, penalty=penalty, margin=margin, terminal=mdp.terminal).reward
                fraction = start_value(mdp, optimal_policy(mdp, reward)) / start_value(mdp, expert)
                print(f"| {name} | {penalty} | {margin} | {np.abs(reward).max():.3f} | {fraction:.3f} |")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--demos", nargs="+", type=int, default=[1, 2, 5, 10, 20, 50, 100])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    parser.add_argument("--out", default=str(ROOT / "docs" / "images" / "irl_demos.png"))
    parser.add_argument("--penalty-sweep", action="store_true", help="only the LP's penalty sweep, full policy")
    args = parser.parse_args()
    if args.penalty_sweep:
        penalty_sweep()
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(WORLD_SETTINGS), figsize=(11, 4))
    for ax, (name, (gamma, kwargs)) in zip(axes, WORLD_SETTINGS.items()):
        world = WORLDS[name](gamma, **kwargs)
        mdp = world.mdp
        expert = optimal_policy(mdp)
        phi = one_hot_features(mdp.n_states, mdp.terminal)
        table = {label: np.zeros((len(args.demos), len(args.seeds))) for label in METHODS}
        seconds = dict.fromkeys(METHODS, 0.0)
        for j, seed in enumerate(args.seeds):
            all_demos = record(world.make_env(False), expert, max(args.demos), 1000 * seed, name, 200)
            for i, n in enumerate(args.demos):
                demos = all_demos.first(n)
                for label, (algorithm, extra) in METHODS.items():
                    begin = time.perf_counter()
                    reward, _ = ALGORITHMS[algorithm](mdp, phi, demos, gamma=gamma, **extra)
                    seconds[label] += time.perf_counter() - begin
                    table[label][i, j] = measure(mdp, expert, reward)["value_fraction"]
        runs = len(args.demos) * len(args.seeds)
        print(f"\n{name} (gamma {gamma}), value fraction of the expert's, {len(args.seeds)} seeds\n")
        print("| demonstrations | " + " | ".join(METHODS) + " |")
        print("|---|" + "---|" * len(METHODS))
        for i, n in enumerate(args.demos):
            print(f"| {n} | " + " | ".join(f"{table[m][i].mean():.3f} ({table[m][i].min():.2f})" for m in METHODS)
                  + " |")
        print("| mean s per run | " + " | ".join(f"{seconds[m] / runs:.3f}" for m in METHODS) + " |", flush=True)
        for label in METHODS:
            ax.plot(args.demos, table[label].mean(axis=1), marker="o", label=label)
        ax.set_xscale("log")
        ax.set_xlabel("demonstrations (expert episodes)")
        ax.set_ylabel("value of learned reward's policy / expert's")
        ax.set_title(f"{name}, gamma {gamma}", fontsize=10)
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_ylim(min(-0.5, ax.get_ylim()[0]), 1.1)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
