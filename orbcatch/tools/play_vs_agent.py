"""You against your trained agent, on the same level and the same seeds.

    python -m orbcatch.tools.play_vs_agent --checkpoint outputs/<run dir>            # arrow keys, ESC quits
    python -m orbcatch.tools.play_vs_agent --checkpoint outputs/<run dir> --player left   # a scripted player

The agent plays each seed first (greedy, headless, through its own preprocessing); then you
play the same seed in a window whose title shows the agent's score, with the agent's frame
skip so both act at the same rate.  Both are scored by ``orbcatch.experiment.evaluation.evaluate``: the
unshaped game score.  Needs a display and pygame for ``--player keyboard``.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np
import torch

from orbcatch.config.build import env_factory, env_kwargs
from orbcatch.envs.preprocessing import make_env
from orbcatch.errors import OrbCatchError
from orbcatch.experiment.checkpoint import CheckpointError, find_checkpoint, load_checkpoint
from orbcatch.experiment.evaluation import evaluate
from orbcatch.registry import load_agent
from orbcatch.tools.play import POLICIES

PLAYERS = ("keyboard", *POLICIES)


class PlayerQuit(Exception):
    """The person pressed ESC or closed the window."""


class KeyboardPlayer:
    """``policy(obs_batch) -> actions`` from the arrow keys: LEFT 1, RIGHT 2, neither 0 (NOOP)."""

    def __init__(self) -> None:
        from orbcatch.envs.window import _pygame

        self.pygame = _pygame()

    def caption(self, text: str) -> None:
        if self.pygame.display.get_init():
            self.pygame.display.set_caption(text)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        pg = self.pygame
        if any(e.type == pg.QUIT for e in pg.event.get()) or pg.key.get_pressed()[pg.K_ESCAPE]:
            raise PlayerQuit
        keys = pg.key.get_pressed()
        return np.array([1 if keys[pg.K_LEFT] else 2 if keys[pg.K_RIGHT] else 0])


def scripted_player(name: str, seed: int = 0):
    """The baselines of ``orbcatch.tools.play``: random, always LEFT, always NOOP."""
    rng = np.random.default_rng(seed)
    return {"random": lambda obs: rng.integers(0, 3, len(obs)), "left": lambda obs: np.ones(len(obs), int),
            "noop": lambda obs: np.zeros(len(obs), int)}[name]


def person_env_factory(cfg: Any, render_mode: str | None):
    """The run's level with state observations (nothing to preprocess for a person), the run's
    frame skip, and a window for ``render_mode="human"``."""
    kwargs = {**env_kwargs(cfg), "obs_type": "state"}
    skip = int(cfg.preprocess.get("frame_skip", 1)) if "preprocess" in cfg else 1
    return lambda _mode=None: make_env(cfg.env.id, kwargs, cfg.env.get("max_episode_steps"),
                                       {"frame_skip": skip}, render_mode)


def play_vs_agent(checkpoint: str, episodes: int = 3, seed: int | None = None, player: str = "keyboard",
                  which: str = "best", report=print, trusted: tuple[str, ...] = ()) -> list[dict[str, Any]]:
    """Rows ``{"seed", "you", "agent"}``, one per episode played (fewer if the person quits).
    ``trusted``: dotted paths outside orbcatch.* the checkpoint's config may build."""
    if player not in PLAYERS:
        raise OrbCatchError(f"unknown player {player!r}; allowed: {list(PLAYERS)}")
    try:
        find_checkpoint(checkpoint, name=f"{which}.pt")
    except CheckpointError:
        which = "last"  # a run without best.pt: its last checkpoint
    state = load_checkpoint(checkpoint, name=f"{which}.pt", trusted=trusted)
    agent_, cfg = load_agent(state, torch.device("cpu"))
    act = agent_.act
    if cfg.env.get("family") != "orbcatch":
        raise OrbCatchError(f"the checkpoint's env is {cfg.env.id}; allowed: an OrbCatch level")
    seed = int(cfg.eval.seed) if seed is None else seed
    agent = evaluate(lambda obs: act(obs, 0.0), env_factory(cfg), episodes, seed)
    you = KeyboardPlayer() if player == "keyboard" else scripted_player(player, seed)
    factory = person_env_factory(cfg, "human" if player == "keyboard" else None)
    rows: list[dict[str, Any]] = []
    report(f"{cfg.env.kwargs.level.get('name', cfg.env.id)}, checkpoint at step {state['global_step']:,}: "
           f"{episodes} seeds from {seed}")
    for k, agent_score in enumerate(agent["scores"]):
        if isinstance(you, KeyboardPlayer):
            you.caption(f"OrbCatch seed {seed + k}: the agent scored {agent_score:+.0f} -- your turn")
        try:
            mine = evaluate(you, factory, 1, seed + k)["scores"][0]
        except PlayerQuit:
            break
        rows.append({"seed": seed + k, "you": mine, "agent": agent_score})
        report(f"seed {seed + k}: you {mine:+.0f}, the agent {agent_score:+.0f}")
    if rows:
        report(score_table(rows))
    return rows


def score_table(rows: list[dict[str, Any]]) -> str:
    lines = ["| seed | you | agent |", "|---|---|---|"]
    lines += [f"| {r['seed']} | {r['you']:+.0f} | {r['agent']:+.0f} |" for r in rows]
    you, agent = (float(np.mean([r[k] for r in rows])) for k in ("you", "agent"))
    won = sum(r["you"] > r["agent"] for r in rows)
    lost = sum(r["you"] < r["agent"] for r in rows)
    lines.append(f"| mean | {you:+.2f} | {agent:+.2f} |")
    lines.append(f"you won {won}, the agent won {lost}, {len(rows) - won - lost} drawn")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m orbcatch.tools.play_vs_agent", description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", required=True, help="a run directory or .pt file")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--seed", type=int, default=None, help="default: the run's eval.seed")
    parser.add_argument("--player", default="keyboard", choices=PLAYERS)
    parser.add_argument("--which", default="best", choices=("best", "last"))
    parser.add_argument("--trust", nargs="*", default=[], help="dotted paths outside orbcatch.* the checkpoint may build")
    args = parser.parse_args(argv)
    try:
        play_vs_agent(args.checkpoint, args.episodes, args.seed, args.player, args.which, trusted=tuple(args.trust))
    except (OrbCatchError, ImportError) as err:  # the user's mistakes; a bug keeps its traceback
        parser.exit(2, f"error: {err}\n")


if __name__ == "__main__":
    main()
