"""Debugging tools of the slide's fifth task, on the command line.

    python -m orbcatch.tools.debug frames env=level4 preprocess=gray64_stack4 --out stack.png
    python -m orbcatch.tools.debug video --checkpoint outputs/<run dir> --out q_values.gif
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf

from orbcatch.config.build import env_factory
from orbcatch.config.compose import compose_config
from orbcatch.errors import OrbCatchError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.experiment.debug import QValueRecorder, action_names, frame_stack_grid, save_png
from orbcatch.experiment.evaluation import evaluate
from orbcatch.experiment.video import write_video
from orbcatch.registry import load_agent


def _config(checkpoint: str | None, overrides: list[str], trusted: tuple[str, ...] = ()):
    if checkpoint:
        return OmegaConf.create(load_checkpoint(checkpoint, trusted=trusted)["config"])
    return compose_config(overrides)


def stack_png(cfg: Any, out: str | Path, steps: int = 12, seed: int = 0) -> Path:
    """The frame stack after ``steps`` random steps of the configured env and preprocessing."""
    env = env_factory(cfg)()
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    for _ in range(steps):
        obs, *_ = env.step(env.action_space.sample())
    env.close()
    grid = frame_stack_grid(obs)
    if grid is None:
        raise OrbCatchError(f"observations of shape {np.shape(obs)} are a state vector, not an image; "
                         "allowed: a pixel env (env.kwargs.obs_type=pixels)")
    return save_png(grid, out)


def q_value_video(checkpoint: str, out: str | Path, seed: int = 1_000_000, steps: int = 300,
                  trusted: tuple[str, ...] = ()) -> dict[str, Any]:
    """One greedy evaluation episode of a checkpoint, Q-values beside every frame.
    ``trusted``: dotted paths outside orbcatch.* the checkpoint's config may build."""
    state = load_checkpoint(checkpoint, trusted=trusted)
    agent, cfg = load_agent(state, torch.device("cpu"))
    act = agent.act
    if not hasattr(agent, "q_values"):
        raise OrbCatchError(f"checkpoint of agent {cfg.agent.name!r} has no Q-values to draw; allowed: dqn, nfq")
    recorder = QValueRecorder(agent, steps)
    result = evaluate(lambda obs: act(obs, 0.0), env_factory(cfg), 1, seed, True, recorder)
    frames = recorder.annotate(result.pop("frames")[:steps], action_names(cfg.env.get("family"), agent.n_actions))
    write_video(frames, out)
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orbcatch.tools.debug", description=__doc__.split("\n")[0])
    parser.add_argument("mode", choices=("frames", "video"))
    parser.add_argument("overrides", nargs="*", help="Hydra overrides (frames without --checkpoint)")
    parser.add_argument("--checkpoint", default=None, help="a run directory or .pt file")
    parser.add_argument("--out", default=None)
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--steps", type=int, default=None)
    parser.add_argument("--trust", nargs="*", default=[], help="dotted paths outside orbcatch.* the checkpoint may build")
    args = parser.parse_args(argv)
    trusted = tuple(args.trust)
    try:
        if args.mode == "frames":
            path = stack_png(_config(args.checkpoint, args.overrides, trusted), args.out or "outputs/frame_stack.png",
                             args.steps or 12, args.seed or 0)
            print(f"wrote {path}")
        else:
            if not args.checkpoint:
                parser.error("video needs --checkpoint (a trained run)")
            out = args.out or "outputs/q_values.gif"
            result = q_value_video(args.checkpoint, out, 1_000_000 if args.seed is None else args.seed,
                                   args.steps or 300, trusted)
            print(f"wrote {out}: game score {result['return_mean']:.2f}")
    except (OrbCatchError, ImportError) as err:  # the user's mistakes; a bug keeps its traceback
        parser.exit(2, f"error: {err}\n")
    return 0


if __name__ == "__main__":
    main()
