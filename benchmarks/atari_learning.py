"""DQN on an Atari game at a budget this CPU can run: the periodic evaluations beside the random
policy (issue 17 item 3; lecture 002, "Deep Q-learning: the arcade game case").

    python benchmarks/atari_learning.py                           # ALE/RoadRunner-v5, 50k agent steps, seed 0
    python benchmarks/atari_learning.py --game ALE/KungFuMaster-v5 --steps 60000 --out outputs/atari_f1 \
        --override agent.train_freq=1 agent.exploration_fraction=0.5  # learned: 5480 vs random 500, 64 min
    python benchmarks/atari_learning.py --collect                 # only print the table of the runs already made
    python benchmarks/atari_learning.py --update-cost             # the CPU ms of one update: what a longer run costs

Each run is ``python train.py experiment=atari_dqn env.id=<game>`` with the budget scaled down:
``total_steps=<steps>``, a replay memory as large as the run, learning from step 2000, epsilon
falling 1 -> 0.01 over the first 20% of the steps, 5 evaluation episodes (epsilon 0.05, Mnih et al.'s
evaluation policy) every 10k steps.  Road Runner is the default because data-efficient agents
leave its random score (about 0) fastest in the Atari-100k benchmark; at 50k steps with an update
every 4 ours had not (docs/atari.md).  The table has the game score of every periodic evaluation
beside the random policy on the same evaluation seeds.  One torch thread, one process
(``agent.actor_learner=false``); run directories in outputs/atari/; SIGTERM stops a run with its
``last.pt`` saved (``python train.py resume=<run dir>`` continues it).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Any

from omegaconf import open_dict

sys.path.insert(0, str(Path(__file__).resolve().parent))
from atari_throughput import random_score  # noqa: E402

from orbcatch.config.compose import compose_config  # noqa: E402
from orbcatch.errors import RunStopped  # noqa: E402
from orbcatch.training import train  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def overrides(game: str, steps: int, seed: int, eval_every: int = 10_000, episodes: int = 5,
              learning_starts: int = 2000, extra: tuple[str, ...] = ()) -> list[str]:
    """train.py's overrides for one learning-check run (the command in the module docstring)."""
    return ["experiment=atari_dqn", f"env.id={game}", f"total_steps={steps}",
            f"agent.learning_starts={learning_starts}", "agent.exploration_fraction=0.2",
            f"agent.buffer_size={steps}", f"eval.every_steps={eval_every}", f"eval.episodes={episodes}",
            f"checkpoint.every_steps={eval_every}", "eval.video=false", "progress=false", "torch_threads=1",
            "agent.actor_learner=false", f"seed={seed}", *extra]


def run_dir(out: Path, game: str, steps: int, seed: int) -> Path:
    """outputs/atari/<game>_<steps/1000>k_s<seed>, e.g. roadrunner_50k_s0."""
    slug = game.split("/")[-1].split("-")[0].lower()
    return out / f"{slug}_{steps // 1000}k_s{seed}"


def learn(game: str, steps: int, seed: int, out: Path, **kw: Any) -> dict[str, Any]:
    """Train one run unless its eval.json exists; return that eval.json."""
    dest = run_dir(out, game, steps, seed)
    if not (dest / "eval.json").is_file():
        cfg = compose_config(overrides(game, steps, seed, **kw))
        with open_dict(cfg):
            cfg.run_dir = str(dest)
        try:
            train(cfg)
        except RunStopped as stop:  # SIGTERM: last.pt is saved; the message says how to continue
            raise SystemExit(f"stopped: {stop}") from None
    return json.loads((dest / "eval.json").read_text())


def table(game: str, results: dict[int, dict[str, Any]], random: float, episodes: int,
          extra: tuple[str, ...] = ()) -> list[str]:
    """Markdown: one row per seed, the game score at each periodic evaluation, and the random policy
    (``extra``: the --override values, named in the rows' label)."""
    label = "DQN, `experiment=atari_dqn` scaled" + (f", `{' '.join(extra)}`" if extra else "")
    marks = sorted({h["step"] for r in results.values() for h in r["history"]})
    lines = [f"| {game} | seed | " + " | ".join(f"at {m // 1000}k" if m % 1000 == 0 else f"at {m}" for m in marks) + " | wall-clock |",
             "|---|---|" + "---|" * len(marks) + "---|"]
    for seed, r in sorted(results.items()):
        at = {h["step"]: h["return_mean"] for h in r["history"]}
        cells = " | ".join(f"{at[m]:.0f}" if m in at else "" for m in marks)
        lines.append(f"| {label} | {seed} | {cells} | {r['wall_seconds'] / 60:.0f} min |")
    lines.append(f"| random policy ({episodes} episodes, the same seeds) | | {random:.0f} |" + " |" * len(marks))
    return lines


def update_cost(n: int = 40, batch: int = 32, n_actions: int = 18) -> float:
    """Milliseconds of CPU time (this thread) of one Double-DQN update of the Nature CNN: the online
    and target nets on s', the online net on s, a backward pass and an Adam step, one torch thread."""
    import copy
    import time

    import torch
    import torch.nn.functional as F

    from orbcatch.dqn.networks import nature_cnn

    torch.set_num_threads(1)
    net = nature_cnn((4, 84, 84), n_actions)
    target, opt = copy.deepcopy(net), torch.optim.Adam(net.parameters(), lr=1e-4)
    gen = torch.Generator().manual_seed(0)
    obs = torch.randint(0, 256, (batch, 4, 84, 84), dtype=torch.uint8, generator=gen)
    next_obs, actions = obs.roll(1, 0), torch.randint(0, n_actions, (batch, 1), generator=gen)

    def update() -> None:
        with torch.no_grad():
            best = net(next_obs.float() / 255).argmax(1, keepdim=True)
            y = target(next_obs.float() / 255).gather(1, best)
        loss = F.smooth_l1_loss(net(obs.float() / 255).gather(1, actions), y)
        opt.zero_grad()
        loss.backward()
        opt.step()

    for _ in range(5):  # warm-up
        update()
    start = time.thread_time()
    for _ in range(n):
        update()
    return (time.thread_time() - start) / n * 1000


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--game", default="ALE/RoadRunner-v5")
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--eval-every", type=int, default=10_000)
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument("--learning-starts", type=int, default=2000)
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "atari")
    parser.add_argument("--override", nargs="*", default=[],
                        help="more train.py overrides (not in the run directory's name: give each set its own --out)")
    parser.add_argument("--collect", action="store_true", help="only print the table of the runs already made")
    parser.add_argument("--update-cost", action="store_true", help="only print the CPU ms of one Nature-CNN update")
    args = parser.parse_args(argv)
    if args.update_cost:
        print(f"one Double-DQN update of the Nature CNN, batch 32, one thread: {update_cost():.1f} ms of CPU time")
        return
    logging.basicConfig(level=logging.INFO, format="[%(asctime)s] %(message)s", datefmt="%H:%M:%S")  # train's log
    if args.eval_every <= 0 or args.eval_every > args.steps:
        raise SystemExit(f"error: --eval-every = {args.eval_every}; allowed: 1 to --steps ({args.steps})")
    kw = {"eval_every": args.eval_every, "episodes": args.eval_episodes, "learning_starts": args.learning_starts,
          "extra": tuple(args.override)}
    compose_config(overrides(args.game, args.steps, args.seeds[0], **kw))  # bad input: one line before any work
    results = {}
    for seed in args.seeds:
        done = run_dir(args.out, args.game, args.steps, seed) / "eval.json"
        if args.collect:
            if done.is_file():
                results[seed] = json.loads(done.read_text())
            continue
        results[seed] = learn(args.game, args.steps, seed, args.out, **kw)
    if not results:
        raise SystemExit(f"error: no finished run of {args.game} at {args.steps} steps in {args.out}; "
                         "allowed: run without --collect first")
    random, _, _ = random_score(args.game, args.eval_episodes, int(compose_config([]).eval.seed))
    print("\n".join(table(args.game, results, random, args.eval_episodes, tuple(args.override))))


if __name__ == "__main__":
    main()
