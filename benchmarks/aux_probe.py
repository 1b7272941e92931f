"""What the auxiliary head knows: its predicted state vector against the true one, on fresh episodes.

    python benchmarks/aux_probe.py outputs/ladder/pix84_level2_aux1_s0 [--episodes 5]

A run trained with ``agent.aux_state_weight > 0`` (orbcatch/dqn/aux_state.py) plays ``--episodes``
greedy episodes (seeds 2000000...: neither training's nor the evaluation's) in its own training env;
at every agent step the head's g(phi(s)) is set beside the env's x(s).  Printed: the fraction of
each entry's variance the head explains (R^2 = 1 - mean squared error / variance) for the basket
and the two lowest orbs, and the squared error summed over the state's entries (the aux loss).
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from orbcatch.config.build import env_factory
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.registry import load_agent

ENTRIES = {0: "basket x", 1: "basket vx", 4: "orb 1 x", 5: "orb 1 y", 6: "orb 1 vx", 7: "orb 1 vy",
           10: "orb 2 x", 11: "orb 2 y"}  # orbcatch/envs/orb_catch.py: 4 basket entries, then 6 per orb


def probe(run: str, episodes: int, checkpoint: str = "last.pt") -> dict[str, float]:
    agent, cfg = load_agent(load_checkpoint(run, checkpoint), torch.device("cpu"))
    if not hasattr(agent, "predict_state"):
        raise SystemExit(f"{run} was trained without the auxiliary state loss; allowed: a run with agent.aux_state_weight > 0")
    env, true, predicted = env_factory(cfg)(), [], []
    for ep in range(episodes):
        obs, _ = env.reset(seed=2_000_000 + ep)
        done = False
        while not done:
            true.append(env.unwrapped.state_vector())
            predicted.append(agent.predict_state(np.asarray(obs)[None])[0])
            obs, _, terminated, truncated, _ = env.step(int(agent.q_values(np.asarray(obs)[None]).argmax()))
            done = terminated or truncated
    env.close()
    x, p = np.array(true), np.array(predicted)
    out = {name: float(1 - ((x[:, i] - p[:, i]) ** 2).mean() / x[:, i].var()) for i, name in ENTRIES.items()
           if x[:, i].var() > 0}
    return {**out, "frames": len(x), "squared error": float(((x - p) ** 2).sum(1).mean())}


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run", help="a run directory trained with agent.aux_state_weight > 0")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--checkpoint", default="last.pt")
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    res = probe(args.run, args.episodes, args.checkpoint)
    print(f"{res.pop('frames')} frames; squared error {res.pop('squared error'):.3f}; "
          + "; ".join(f"{name} R2 {r2:.2f}" for name, r2 in res.items()))


if __name__ == "__main__":
    main()
