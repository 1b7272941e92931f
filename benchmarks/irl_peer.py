"""Our MaxEnt IRL beside the peer, the `imitation` library's maximum-causal-entropy IRL, on the same
gridworlds and the same demonstrations: value of the learned reward's optimal policy under the true
reward (fraction of the expert's) and wall time (the speed ratio).

imitation 1.0.1 pins gymnasium 0.29 and stable-baselines3 2.2, which would break the project's .venv, so
the peer lives in its own venv, made on first use (torch==2.13.0 first, then imitation), and runs as a
subprocess (benchmarks/irl_peer_mce.py) over the demonstrations saved to a file:

    .venv/bin/python benchmarks/irl_peer.py            # creates .venv-imitation if missing (needs PyPI)
    .venv/bin/python benchmarks/irl_peer.py --demos 5 20 --seeds 0 1

Both learn a state reward from one-hot state features, undiscounted, over the same horizon of T states
(demonstrations padded with their absorbing terminal state); both then plan with policy iteration at
gamma = 0.99 (4x3) or 0.9 (4x4) and are evaluated exactly under the true reward.  The like-for-like
comparison is our causal backup (``causal=True``, what MCE IRL computes); the 2008 backup is shown
beside it.  Ours: 1000 plain gradient steps (lr 0.1); the peer: Adam (lr 0.05) until its l_inf
occupancy gap is below 1e-3 or 1000 iterations.  Times are CPU seconds of the learning call
(the machine may be shared; wall-clock ratios are printed too).
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from orbcatch.irl.demonstrations import record
from orbcatch.irl.features import one_hot_features
from orbcatch.irl.maxent import maxent_irl
from orbcatch.irl.planning import optimal_policy
from orbcatch.irl.runner import measure
from orbcatch.tabular.worlds import WORLDS

ROOT = Path(__file__).resolve().parents[1]
PEER_VENV = ROOT / ".venv-imitation"
PEER_PY = PEER_VENV / "bin" / "python"
WORLD_GAMMA = {"gridworld_4x3": 0.99, "gridworld_qlearning": 0.9}


def ensure_peer() -> None:
    """Create .venv-imitation with torch==2.13.0 (the CPU wheel, first) and then imitation."""
    if PEER_PY.exists() and subprocess.run([str(PEER_PY), "-c", "import imitation.algorithms.mce_irl"],
                                           capture_output=True).returncode == 0:
        return
    print(f"creating {PEER_VENV} (torch==2.13.0, then imitation) ...", flush=True)
    subprocess.run(["python3", "-m", "venv", str(PEER_VENV)], check=True)
    pip = [str(PEER_VENV / "bin" / "pip"), "install", "-q"]
    subprocess.run(pip + ["torch==2.13.0"], check=True)
    subprocess.run(pip + ["imitation"], check=True)


def run_peer(P: np.ndarray, start: np.ndarray, horizon: int, demos, seed: int, lr: float, max_iter: int,
             linf_eps: float) -> tuple[np.ndarray, float, float, int]:
    states = np.array([np.concatenate([s, np.full(horizon + 1 - len(s), s[-1])])[:horizon + 1] for s, _ in
                       demos.trajectories])  # padded with the absorbing terminal state, (m, horizon + 1)
    actions = np.array([np.concatenate([a, np.zeros(horizon - len(a), np.int64)])[:horizon] for _, a in
                        demos.trajectories])
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = Path(tmp) / "in.npz", Path(tmp) / "out.npz"
        np.savez(src, P=P, start=start, horizon=horizon, states=states, actions=actions, seed=seed, lr=lr,
                 max_iter=max_iter, linf_eps=linf_eps)
        subprocess.run([str(PEER_PY), str(ROOT / "benchmarks" / "irl_peer_mce.py"), str(src), str(dst)], check=True)
        out = np.load(dst)
        return out["reward"], float(out["wall"]), float(out["cpu"]), int(out["iterations"])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--worlds", nargs="+", default=list(WORLD_GAMMA))
    parser.add_argument("--demos", nargs="+", type=int, default=[5, 20, 100])
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--horizon", type=int, default=50, help="T states, both methods")
    parser.add_argument("--iterations", type=int, default=1000, help="ours: gradient steps (lr 0.1)")
    parser.add_argument("--peer-lr", type=float, default=0.05, help="the peer's Adam learning rate")
    parser.add_argument("--peer-max-iter", type=int, default=1000)
    parser.add_argument("--peer-linf-eps", type=float, default=1e-3, help="the peer's stopping threshold")
    args = parser.parse_args()
    ensure_peer()
    print("| world | demos | ours, 2008 backup | ours, causal backup | peer (imitation MCE IRL) | ours causal: CPU s "
          "| peer: CPU s (iterations) | peer / ours, CPU | peer / ours, wall |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in args.worlds:
        world = WORLDS[name](WORLD_GAMMA[name])
        mdp = world.mdp
        expert = optimal_policy(mdp)
        phi = one_hot_features(mdp.n_states, mdp.terminal)
        for n in args.demos:
            rows = []
            for seed in args.seeds:
                demos = record(world.make_env(False), expert, n, 1000 * seed, name, 200)
                path = maxent_irl(mdp, phi, demos, lr=0.1, iterations=args.iterations, horizon=args.horizon)
                begin, cpu = time.perf_counter(), time.process_time()
                ours = maxent_irl(mdp, phi, demos, lr=0.1, iterations=args.iterations, horizon=args.horizon,
                                  causal=True)
                wall_ours, cpu_ours = time.perf_counter() - begin, time.process_time() - cpu
                start = np.bincount([int(s[0]) for s, _ in demos.trajectories], minlength=mdp.n_states) / n
                peer_reward, wall_peer, cpu_peer, iterations = run_peer(mdp.P, start, args.horizon - 1, demos, seed,
                                                              args.peer_lr, args.peer_max_iter, args.peer_linf_eps)
                peer_reward = peer_reward - peer_reward[mdp.terminal].mean()  # R(terminal) = 0, as ours
                rows.append([measure(mdp, expert, r)["value_fraction"] for r in (path.reward, ours.reward, peer_reward)]
                            + [cpu_ours, cpu_peer, iterations, wall_ours, wall_peer])
            a = np.array(rows)
            cells = " | ".join(f"{a[:, i].mean():.3f} (min {a[:, i].min():.3f})" for i in range(3))
            print(f"| {name} | {n} | {cells} | {a[:, 3].mean():.2f} | {a[:, 4].mean():.2f} ({a[:, 5].mean():.0f}) "
                  f"| {a[:, 4].mean() / a[:, 3].mean():.0f}x | {a[:, 7].mean() / a[:, 6].mean():.0f}x |", flush=True)


if __name__ == "__main__":
    main()
