"""The front door of the grasp learners: ``python train.py env=grasp_mug agent=grasp_search``.

``train(cfg)`` hands a config with ``agent.family: grasping`` to :func:`run_grasping`. It checks
every field first (one ``ConfigError`` line naming the key and its allowed values, before any
simulation and before the run directory exists), runs the experiment named by ``agent.name``
and writes the run directory as the tabular runner does: ``eval.json``, TensorBoard events in
``tb/``, the experiment's figure(s) as PNG and ``grasps.gif`` (the hand closing on grasps).
"""

from __future__ import annotations

import inspect
import json
import time
from pathlib import Path
from typing import Any

from orbcatch.errors import ConfigError
from orbcatch.grasping.cascade import run_cascade
from orbcatch.grasping.env import GraspEnv
from orbcatch.grasping.hand import HANDS, Hand
from orbcatch.grasping.partition import run_partition
from orbcatch.grasping.search import run_search
from orbcatch.grasping.self_evaluative import run_self_evaluative
from orbcatch.grasping.shapes import OBJECTS

META = ("family", "name", "_target_", "id")
TD = {"alpha": 0.5, "gamma": 0.9, "lambda_": 0.8, "epsilon": 0.3, "method": "sarsa", "trace": "replacing"}
EXPERIMENTS: dict[str, dict[str, Any]] = {  # agent.name -> its fields and defaults
    "grasp_search": {**TD, "beta": 0.95, "cutoff": True, "episodes": 800, "max_steps": 30, "compare": True},
    "grasp_partition": {"alpha": 0.5, "gamma": 0.9, "epsilon": 0.1, "episodes": 300, "max_steps": 200,
                        "eval_starts": 50},
    "grasp_self_evaluative": {"alpha": 0.5, "gamma": 0.9, "epsilon": 0.1, "episodes": 1500, "max_steps": 60,
                              "eval_starts": 30},
    "grasp_cascade": {"alpha": 0.5, "gamma": 0.9, "epsilon": 0.1, "episodes": 200, "max_steps": 400, "stages": 3,
                      "exploration": "interval", "compare_exploration": True, "finest_cm": 0.25, "finest_rad": 0.025,
                      "eval_starts": 30},
}
RANGES = {"alpha": (0.0, 1.0, False), "gamma": (0.0, 1.0, True), "lambda_": (0.0, 1.0, True),
          "epsilon": (0.0, 1.0, True), "beta": (0.0, 1.0, True), "mu": (0.0, 5.0, True), "mu_table": (0.0, 5.0, True)}
CHOICES = {"method": ("sarsa", "watkins"), "trace": ("replacing", "accumulating"), "hand": HANDS,
           "object": tuple(OBJECTS), "obs_type": ("grid", "state", "pixels"), "start": ("random", "centre"),
           "exploration": ("greedy", "randomized", "interval")}
POSITIVE_INTS = ("episodes", "max_steps", "n_xy", "n_theta", "n_spread", "image_size", "stages", "eval_starts")
POSITIVE = ("step_cm", "table_size", "opening", "finest_cm", "finest_rad")
RUNNERS = {"grasp_search": run_search, "grasp_partition": run_partition, "grasp_self_evaluative": run_self_evaluative,
           "grasp_cascade": run_cascade}
ENV_FIELDS = [p for p in inspect.signature(GraspEnv).parameters if p != "render_mode"]


def _plain(node: Any) -> dict[str, Any]:
    from omegaconf import OmegaConf

    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else dict(node)


def check_value(group: str, key: str, value: Any) -> None:
    """One field: its range, choices or type, as one line."""
    where = f"{group}.{key} = {value!r}"
    is_num = isinstance(value, (int, float)) and not isinstance(value, bool)
    if key in RANGES:
        lo, hi, lo_in = RANGES[key]
        if not (is_num and (value >= lo if lo_in else value > lo) and value <= hi):
            raise ConfigError(f"{where}: must lie in {'[' if lo_in else '('}{lo}, {hi}]")
    if key in CHOICES and value not in CHOICES[key]:
        raise ConfigError(f"{where}: allowed values are {', '.join(CHOICES[key])}")
    if key in POSITIVE_INTS and (not isinstance(value, int) or isinstance(value, bool) or value < 1):
        raise ConfigError(f"{where}: must be a positive integer")
    if key in POSITIVE and not (is_num and value > 0):
        raise ConfigError(f"{where}: must be a positive number")
    if key in ("cutoff", "compare", "cache", "compare_exploration") and not isinstance(value, bool):
        raise ConfigError(f"{where}: allowed values are true, false")


def validate(cfg: Any) -> tuple[str, dict[str, Any], dict[str, Any]]:
    """(experiment, its parameters with defaults filled in, the env's keyword arguments)."""
    agent_cfg, env_cfg = _plain(cfg.agent), _plain(cfg.env)
    name = agent_cfg.get("name")
    if name not in EXPERIMENTS:
        raise ConfigError(f"agent.name = {name!r}: allowed grasp experiments are {', '.join(EXPERIMENTS)}")
    if env_cfg.get("family") != "grasping":
        raise ConfigError(f"env={env_cfg.get('name', '?')} is not a grasp world; allowed: env=grasp_mug, "
                          "grasp_telephone, grasp_box, ... (conf/env/grasp_*.yaml)")
    params = dict(EXPERIMENTS[name])
    for key, value in agent_cfg.items():
        if key in META:
            continue
        if key not in params:
            raise ConfigError(f"agent.{key}: not a field of {name}; allowed fields: {', '.join(params)}")
        check_value("agent", key, value)
        params[key] = value
    env_kwargs = {k: v for k, v in env_cfg.items() if k not in META}
    for key, value in env_kwargs.items():
        if key not in ENV_FIELDS:
            raise ConfigError(f"env.{key}: not a field of the grasp world; allowed fields: {', '.join(ENV_FIELDS)}")
        if value is not None:
            check_value("env", key, value)
    if env_kwargs.get("obs_type", "grid") != "grid":
        raise ConfigError(f"env.obs_type = {env_kwargs['obs_type']!r}: the grasp learners read the pose grid; "
                          "allowed: grid (state and pixels are for gym.make('orbcatch/Grasp-v0', ...))")
    defaults = {p.name: p.default for p in inspect.signature(GraspEnv).parameters.values()}
    width = Hand(env_kwargs.get("hand", defaults["hand"]), opening=env_kwargs.get("opening", defaults["opening"])).width
    table = env_kwargs.get("table_size", defaults["table_size"])
    if width > table:
        raise ConfigError(f"env.opening = {env_kwargs.get('opening', defaults['opening'])!r}: the open hand "
                          f"({width:g} cm) is wider than the table (env.table_size = {table!r}); allowed: "
                          f"2 (opening + finger radius) <= table_size")
    return name, params, env_kwargs


def run_grasping(cfg: Any, run_dir: Path | str) -> dict[str, Any]:
    """Run one grasp experiment; return (and write to ``run_dir/eval.json``) its summary."""
    name, params, env_kwargs = validate(cfg)
    seed = int(cfg.get("seed", 0) or 0)
    eval_cfg = cfg.get("eval", None) or {}
    eval_episodes, eval_seed = int(eval_cfg.get("episodes", 10)), int(eval_cfg.get("seed", seed + 1_000_000))
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)  # after every check: a refused run leaves no directory
    start = time.perf_counter()
    outcome = RUNNERS[name](env_kwargs, params, seed, eval_episodes, eval_seed)
    summary = {**outcome.summary, "seed": seed, "env": env_kwargs, "params": params,
               "wall_seconds": time.perf_counter() - start}
    for stem, fig in outcome.figures.items():
        fig.savefig(run_dir / f"{stem}.png", dpi=90)
    _log_tensorboard(run_dir, outcome, summary)
    if outcome.frames:
        from orbcatch.experiment.video import write_video

        write_video(outcome.frames, run_dir / "grasps.gif", fps=12)
    with open(run_dir / "eval.json", "w") as f:
        json.dump(summary, f, indent=1, default=str)
    print(f"{name} on {env_kwargs.get('object', 'mug')}: " + ", ".join(
        f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in outcome.summary.items()
        if isinstance(v, (int, float, str))))
    return summary


def _log_tensorboard(run_dir: Path, outcome: Any, summary: dict[str, Any]) -> None:
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(run_dir / "tb"))
    hparams = {**summary["params"], **summary["env"]}
    writer.add_text("hyperparameters", "|param|value|\n|-|-|\n" + "\n".join(f"|{k}|{v}|" for k, v in hparams.items()))
    for tag, value, step in outcome.scalars:
        writer.add_scalar(tag, value, step)
    writer.add_scalar("eval/return_mean", summary["return_mean"], 0)
    for stem, fig in outcome.figures.items():
        writer.add_figure(f"eval/{stem}", fig, 0)
    writer.close()
