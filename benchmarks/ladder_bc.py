"""Can the DQN's own network play a level from its own input?  Behaviour cloning of the scripted expert.

    python benchmarks/ladder_bc.py --level level2 --episodes 40          # pixels, the preset's frames and small_cnn
    python benchmarks/ladder_bc.py --level level2 --episodes 40 --state  # the state vector and the MLP
    python benchmarks/ladder_bc.py --level level2 --episodes 600 --val-episodes 60 model=nature_cnn  # any override
    python benchmarks/ladder_bc.py --level level4 --episodes 300 --expert expert_cue  # the goal read from the band

A diagnostic of the goal ladder (docs/ladder.md): the DQN from pixels stays far below the same
DQN on the state vector.  Either the input (84x84 gray frames, 4 stacked, frame skip 4) and
small_cnn cannot carry a good policy, or they can and reinforcement learning does not find it in
the budget.  Supervised learning settles it: the scripted expert (``orbcatch.envs.expert``) plays
``--episodes`` training episodes in the *training* env (the preset's preprocessing, built by
``env_factory``), each agent step's observation is labelled with the expert's action, the
preset's Q-network is trained by cross-entropy on its outputs as logits (Adam, minibatches of 64),
and its greedy policy plays the evaluation episodes of the ladder (seeds 1000000...).  The same
network class, input and control rate as the DQN; only the learning signal differs.  Trailing
arguments are Hydra overrides of the preset (another network, frame skip, frame size), so the
same test screens a change of architecture or input in minutes before a DQN run spends an hour on
it.  ``--val-episodes N`` plays N more expert episodes (the seeds after the training ones) and
reports the accuracy on them after every epoch: the training accuracy alone cannot tell
memorising the demonstrations from learning the mapping.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from hydra.errors import HydraException

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_jobs import STATE  # noqa: E402
from ladder_runs import compose  # noqa: E402

from orbcatch.config.build import env_factory, q_network  # noqa: E402
from orbcatch.envs.expert import make_policy  # noqa: E402
from orbcatch.errors import OrbCatchError  # noqa: E402
from orbcatch.training import prepare  # noqa: E402


def demonstrations(cfg, episodes: int, seed: int, expert: str = "expert") -> tuple[np.ndarray, np.ndarray, float]:
    """(observations, expert actions, the expert's mean game score) over ``episodes`` episodes;
    ``expert="expert_cue"``: the expert that follows only the goal shown now (level 4's band),
    whose choices the frames determine, where ``"expert"`` also foresees the goal's next flip."""
    env = env_factory(cfg)()
    expert = make_policy(expert, frame_skip=int(cfg.preprocess.frame_skip))
    obs_all, act_all, scores = [], [], []
    for ep in range(episodes):
        obs, info = env.reset(seed=seed + ep)
        done = False
        while not done:
            action = expert(env)
            obs_all.append(np.asarray(obs))
            act_all.append(action)
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        scores.append(info["game_score"])
    env.close()
    return np.stack(obs_all), np.asarray(act_all, np.int64), float(np.mean(scores))


@torch.no_grad()
def accuracy(net: torch.nn.Module, obs: np.ndarray, actions: np.ndarray) -> float:
    """The fraction of ``obs`` whose greedy action is the expert's."""
    hits = sum(int((net(torch.from_numpy(obs[i:i + 256])).argmax(1) == torch.from_numpy(actions[i:i + 256])).sum())
               for i in range(0, len(obs), 256))
    return hits / len(obs)


def clone(cfg, obs: np.ndarray, actions: np.ndarray, epochs: int, seed: int,
          val: tuple[np.ndarray, np.ndarray] | None = None) -> torch.nn.Module:
    torch.manual_seed(seed)
    net = q_network(cfg, obs.shape[1:], 3)
    opt = torch.optim.Adam(net.parameters(), lr=5e-4)
    rng = np.random.default_rng(seed)
    x_all, y_all = torch.from_numpy(obs), torch.from_numpy(actions)
    for epoch in range(epochs):
        order, hits = rng.permutation(len(obs)), 0
        for start in range(0, len(obs), 64):
            idx = torch.from_numpy(order[start:start + 64])
            logits = net(x_all[idx])
            loss = F.cross_entropy(logits, y_all[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            hits += int((logits.argmax(1) == y_all[idx]).sum())
        held_out = f", held-out accuracy {accuracy(net, *val):.1%}" if val is not None else ""
        print(f"  epoch {epoch + 1}: training accuracy {hits / len(obs):.1%}{held_out}", flush=True)
    return net


@torch.no_grad()
def play(cfg, net: torch.nn.Module, episodes: int, seed: int) -> dict[str, float]:
    env = env_factory(cfg)()
    scores, catches, misses = [], 0, 0
    for ep in range(episodes):
        obs, info = env.reset(seed=seed + ep)
        done = False
        while not done:
            action = int(net(torch.from_numpy(np.asarray(obs))[None]).argmax(1))
            obs, _, terminated, truncated, info = env.step(action)
            done = terminated or truncated
        scores.append(info["game_score"])
        catches, misses = catches + info["catches"], misses + info["misses"]
    env.close()
    return {"return_mean": float(np.mean(scores)), "catch_rate": catches / max(catches + misses, 1)}


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--level", default="level2", help="a ladder preset: level2 ... level5, arena2x")
    p.add_argument("--episodes", type=int, default=40, help="expert episodes to learn from")
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--state", action="store_true", help="the state vector and the MLP instead of pixels")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--val-episodes", type=int, default=0, help="more expert episodes for a held-out accuracy")
    p.add_argument("--eval-episodes", type=int, default=10, help="greedy evaluation episodes (the ladder's 10)")
    p.add_argument("--expert", choices=("expert", "expert_cue"), default="expert",
                   help="the demonstrator: expert_cue follows only the goal shown now (levels 4-5)")
    p.add_argument("overrides", nargs="*", help="Hydra overrides after the preset's, e.g. model=nature_cnn")
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    try:  # a bad override or value: one line naming it (and Hydra's allowed options), before any episode
        cfg = compose([f"experiment={args.level}", *(STATE if args.state else []), *args.overrides])
        prepare(cfg)  # train.py's checks that need no env step
    except (HydraException, OrbCatchError) as err:
        message = " ".join(str(err).split()).split(" Config search path:")[0]
        raise SystemExit(f"ladder_bc.py: {message}") from None
    t0 = time.perf_counter()
    obs, actions, expert_score = demonstrations(cfg, args.episodes, seed=args.seed, expert=args.expert)
    counts = np.bincount(actions, minlength=3) / len(actions)
    print(f"{len(obs):,} {args.expert} steps from {args.episodes} episodes (expert {expert_score:.1f} on them; "
          f"actions noop/left/right {counts[0]:.0%}/{counts[1]:.0%}/{counts[2]:.0%}), obs {obs.shape[1:]} "
          f"{obs.dtype}, {time.perf_counter() - t0:.0f} s", flush=True)
    val = None
    if args.val_episodes:
        val_obs, val_actions, _ = demonstrations(cfg, args.val_episodes, seed=args.seed + args.episodes,
                                                 expert=args.expert)
        val = (val_obs, val_actions)
    net = clone(cfg, obs, actions, args.epochs, args.seed, val)
    res = play(cfg, net, episodes=args.eval_episodes, seed=int(cfg.eval.seed))
    what = "state vector, MLP" if args.state else f"pixels {tuple(obs.shape[1:])}, {cfg.model._target_.split('.')[-1]}"
    extra = f" {' '.join(args.overrides)}" if args.overrides else ""
    held_out = f" | {accuracy(net, *val):.1%}" if val is not None else ""
    print(f"| {args.level}{extra} | {what} | {args.episodes} | {len(obs):,}{held_out} | {res['return_mean']:.1f} "
          f"| {100 * res['catch_rate']:.0f}% | {args.eval_episodes} | {time.perf_counter() - t0:.0f} s |")


if __name__ == "__main__":
    main()
