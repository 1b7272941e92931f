"""The front door for TD-Gammon: ``python train.py env=gammon agent=gammon_td_lambda``.

Checks the config (one ``ConfigError`` line, an illegal ``env.start_position`` included, before
any work), then trains the network by TD(lambda) self-play for ``agent.games`` games and, every
``agent.eval_every`` games, plays ``agent.eval_games`` games against each opponent of
``agent.opponents`` on fixed dice seeds (``eval.seed``, each seed twice with colours swapped).
Writes ``eval.json`` (the curve, games per second, the final win rates; ``return_mean`` is the
final win rate against the last opponent), ``win_rate.png``, ``td_gammon.pt`` (the weights, a
plain state dict) and ``tb/``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import torch

from orbcatch.backgammon.board import INITIAL, validate
from orbcatch.backgammon.players import heuristic_player, match, random_player
from orbcatch.backgammon.td_gammon import TDGammonNet, network_player, train
from orbcatch.errors import ConfigError

OPPONENTS = {"random": random_player, "heuristic": heuristic_player}
FIELDS = {"hidden": int, "alpha": float, "lambda_": float, "games": int, "eval_every": int, "eval_games": int,
          "opponents": list}


def _plain(node: Any) -> dict[str, Any]:
    from omegaconf import OmegaConf

    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else dict(node)


def check(cfg: Any) -> dict[str, Any]:
    """The agent's fields and the env's start position; returns the agent's fields and the start."""
    agent = {k: v for k, v in _plain(cfg.agent).items() if k not in ("family", "name")}
    for key, value in agent.items():
        if key not in FIELDS:
            raise ConfigError(f"agent.{key}: not a field of TD-Gammon; allowed fields: {', '.join(FIELDS)}")
        kind = FIELDS[key]
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if kind is int and not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise ConfigError(f"agent.{key} = {value!r}: must be a positive integer")
        if key == "alpha" and not (number and value > 0):
            raise ConfigError(f"agent.alpha = {value!r}: must be a number > 0")
        if key == "lambda_" and not (number and 0 <= value <= 1):
            raise ConfigError(f"agent.lambda_ = {value!r}: must lie in [0, 1]")
    for name in agent.get("opponents", []):
        if name not in OPPONENTS:
            raise ConfigError(f"agent.opponents: {name!r} is unknown; allowed: {', '.join(OPPONENTS)}")
    if agent.get("eval_games", 2) % 2:
        raise ConfigError(f"agent.eval_games = {agent['eval_games']}: must be even (each dice seed is played "
                          "twice, colours swapped)")
    env = _plain(cfg.env)
    unknown = set(env) - {"family", "id", "start_position"}
    if unknown:
        raise ConfigError(f"env.{sorted(unknown)[0]}: not a field of the backgammon env; allowed: start_position")
    start = INITIAL if env.get("start_position") is None else validate(list(env["start_position"]))
    return {**agent, "start": start}


def run_td_gammon(cfg: Any, run_dir: Path | str) -> dict[str, Any]:
    fields = check(cfg)
    seed = int(cfg.get("seed", 0) or 0)
    eval_seed = int((cfg.get("eval", None) or {}).get("seed", 1_000_000))
    games, every, eval_games = fields.get("games", 2000), fields.get("eval_every", 500), fields.get("eval_games", 200)
    opponents = fields.get("opponents", ["random", "heuristic"])
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)  # after every check
    torch.manual_seed(seed)
    net = TDGammonNet(fields.get("hidden", 40))

    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(run_dir / "tb"))
    history: list[dict[str, Any]] = []
    clock = {"train": 0.0, "since": time.perf_counter(), "plies": 0}

    def evaluate(game: int) -> None:
        row: dict[str, Any] = {"games_trained": game}
        for name in opponents:
            result = match(network_player(net), OPPONENTS[name], eval_games, eval_seed, fields["start"])
            row[f"win_rate_vs_{name}"] = result["win_rate"]
            writer.add_scalar(f"eval/win_rate_vs_{name}", result["win_rate"], game)
        history.append(row)
        print("  ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()), flush=True)

    def after_game(game: int, won: int | None, plies: int) -> None:
        clock["plies"] += plies
        writer.add_scalar("charts/plies", plies, game)
        if game % every == 0 or game == games:
            clock["train"] += time.perf_counter() - clock["since"]
            evaluate(game)
            clock["since"] = time.perf_counter()

    evaluate(0)
    clock["since"] = time.perf_counter()
    train(net, games, alpha=fields.get("alpha", 0.1), lambda_=fields.get("lambda_", 0.7), seed=seed,
          start=fields["start"], after_game=after_game)
    final = history[-1]
    summary = {"agent": "td_gammon", "env": "backgammon", "seed": seed, "games": games,
               "train_seconds": clock["train"], "games_per_second": games / clock["train"],
               "plies_per_second": clock["plies"] / clock["train"], "eval_games": eval_games,
               **{k: v for k, v in final.items() if k.startswith("win_rate")},
               "return_mean": final[f"win_rate_vs_{opponents[-1]}"], "history": history}
    torch.save(net.state_dict(), run_dir / "td_gammon.pt")
    curve_figure(history, opponents, f"TD-Gammon, {fields.get('hidden', 40)} hidden units").savefig(
        run_dir / "win_rate.png", dpi=100)
    writer.add_scalar("charts/games_per_second", summary["games_per_second"], games)
    writer.close()
    with open(run_dir / "eval.json", "w") as f:
        json.dump(summary, f, indent=1)
    print(f"{games} games of self-play in {clock['train']:.1f} s ({summary['games_per_second']:.1f} games/s)")
    return summary


def curve_figure(history: list[dict[str, Any]], opponents: list[str], title: str) -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    x = [row["games_trained"] for row in history]
    for name in opponents:
        ax.plot(x, [row[f"win_rate_vs_{name}"] for row in history], marker="o", label=f"vs {name}")
    ax.axhline(0.5, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("self-play games trained")
    ax.set_ylabel("win rate")
    ax.set_ylim(0, 1)
    ax.set_title(title, fontsize=10)
    ax.legend()
    fig.tight_layout()
    return fig
