"""TD-Gammon's learning curve: win rate against the random and the heuristic player vs self-play games,
and the speed of the parts (move generation, self-play, evaluation games).

    .venv/bin/python benchmarks/gammon_train.py                       # 3000 games, ~15 min on one busy core
    .venv/bin/python benchmarks/gammon_train.py --games 500 --every 250 --eval-games 50

Writes docs/images/gammon_win_rate.png and prints a markdown table.  Evaluation: game k uses the
dice of seed eval_seed + k // 2, each seed twice with the colours swapped (players.match).
"""

from __future__ import annotations

import argparse
import random
import time
from pathlib import Path

import torch

from orbcatch.backgammon.board import INITIAL, flip, winner
from orbcatch.backgammon.moves import legal_plays
from orbcatch.backgammon.players import heuristic_player, match, random_player
from orbcatch.backgammon.runner import curve_figure
from orbcatch.backgammon.td_gammon import TDGammonNet, network_player, train

ROOT = Path(__file__).resolve().parents[1]


def move_generation_speed(games: int = 200) -> tuple[float, float]:
    """(legal_plays calls per CPU second, plies per game) over random-vs-random games."""
    rng, plies, spent = random.Random(0), 0, 0.0
    for _ in range(games):
        p = INITIAL
        while True:
            d1, d2 = rng.randint(1, 6), rng.randint(1, 6)
            begin = time.process_time()
            plays = list(legal_plays(p, d1, d2))
            spent += time.process_time() - begin
            q = plays[rng.randrange(len(plays))]
            plies += 1
            if winner(q) == 1:
                break
            p = flip(q)
    return plies / spent, plies / games


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--games", type=int, default=3000)
    parser.add_argument("--every", type=int, default=500)
    parser.add_argument("--eval-games", type=int, default=100)
    parser.add_argument("--hidden", type=int, default=40)
    parser.add_argument("--alpha", type=float, default=0.1)
    parser.add_argument("--lambda_", type=float, default=0.7)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-seed", type=int, default=1_000_000)
    parser.add_argument("--out", default=str(ROOT / "docs" / "images" / "gammon_win_rate.png"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(args.seed)

    calls, plies = move_generation_speed()
    print(f"move generation: {calls:,.0f} legal_plays calls per CPU second (random play, {plies:.1f} plies per game)")
    base = match(heuristic_player, random_player, args.eval_games, args.eval_seed)
    print(f"heuristic vs random: {base['win_rate']:.3f} over {args.eval_games} games")

    net = TDGammonNet(args.hidden)
    history, clock = [], {"train": 0.0, "since": 0.0, "plies": 0, "eval": 0.0, "cpu": 0.0, "cpu_since": 0.0}

    def evaluate(game: int) -> None:
        begin = time.perf_counter()
        row = {"games_trained": game}
        for name, opponent in (("random", random_player), ("heuristic", heuristic_player)):
            row[f"win_rate_vs_{name}"] = match(network_player(net), opponent, args.eval_games, args.eval_seed)["win_rate"]
        clock["eval"] += time.perf_counter() - begin
        history.append(row)
        print(f"| {game} | {row['win_rate_vs_random']:.3f} | {row['win_rate_vs_heuristic']:.3f} | "
              f"{clock['train']:.0f} |", flush=True)

    def after_game(game: int, won: int | None, n: int) -> None:
        clock["plies"] += n
        if game % args.every == 0:
            clock["train"] += time.perf_counter() - clock["since"]
            clock["cpu"] += time.process_time() - clock["cpu_since"]
            evaluate(game)
            clock["since"], clock["cpu_since"] = time.perf_counter(), time.process_time()

    print("| games trained | win rate vs random | win rate vs heuristic | training s so far |")
    print("|---|---|---|---|")
    evaluate(0)
    clock["since"], clock["cpu_since"] = time.perf_counter(), time.process_time()
    train(net, args.games, alpha=args.alpha, lambda_=args.lambda_, seed=args.seed, after_game=after_game)
    if args.games % args.every:
        clock["train"] += time.perf_counter() - clock["since"]
        clock["cpu"] += time.process_time() - clock["cpu_since"]
        evaluate(args.games)
    print(f"self-play: {args.games} games in {clock['train']:.1f} s = {args.games / clock['train']:.2f} games/s, "
          f"{clock['plies'] / clock['train']:.0f} plies/s ({clock['plies'] / args.games:.1f} plies per game); "
          f"evaluation games: {clock['eval']:.1f} s; CPU time of self-play {clock['cpu']:.1f} s = "
          f"{args.games / clock['cpu']:.2f} games per CPU second (the machine is shared: wall > CPU)")
    fig = curve_figure(history, ["random", "heuristic"], f"TD-Gammon ({args.hidden} hidden, alpha {args.alpha}, "
                                                         f"lambda {args.lambda_}), {args.eval_games} games per point")
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
