"""``env=robot_quadruped agent=robot_kohl_stone`` (or robot_random_search, robot_hill_climbing,
robot_cma_es): search a gait for ``agent.budget`` walking trials, then score it on
``eval.episodes`` held-out trials (seeds ``eval.seed + i``).

Writes ``search.png`` (the method's own estimate against evaluations), ``gait.gif`` (one
held-out trial of the found gait), TensorBoard ``charts/estimated_speed`` and ``eval/speed``,
and ``eval.json`` with ``return_mean`` = the mean held-out speed (m/s) and the gait's 12 values.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from orbcatch.errors import ConfigError
from orbcatch.robots.gait import DEFAULT, NAMES, check_gait
from orbcatch.robots.gait_search import WalkingSpeed, held_out_speeds, to_physical, to_unit, walking_trial
from orbcatch.robots.policy_search import METHODS, check_search
from orbcatch.robots.runner import Task, fields, number

ENV = {"duration": 3.0, "push_std": 0.1, "start_gait": None}
AGENT = {
    "kohl_stone": {"budget": 450, "eps": 0.05, "eta": 0.1, "t": 15, "repeats": 3},
    "random_search": {"budget": 450, "repeats": 3},
    "hill_climbing": {"budget": 450, "eps": 0.05, "repeats": 3},
    "cma_es": {"budget": 450, "eps": 0.05, "repeats": 3},
}


def check(env_cfg: dict, agent_cfg: dict, seed: int) -> dict[str, Any]:
    env = fields("env", env_cfg, ENV)
    agent = fields("agent", agent_cfg, AGENT[agent_cfg["name"]])
    number("env.duration", env["duration"], 1.0, 60.0)
    number("env.push_std", env["push_std"], 0.0, 5.0)
    start = DEFAULT if env["start_gait"] is None else check_gait(env["start_gait"], key="env.start_gait")
    method = {k: v for k, v in agent.items() if k != "budget"}
    check_search(**method, budget=agent["budget"])
    per_step = agent.get("t", 1) * agent["repeats"]
    if agent["budget"] < per_step:
        raise ConfigError(f"agent.budget = {agent['budget']} is less than one iteration ({per_step} evaluations); "
                          f"allowed: an integer >= {per_step}")
    return {"env": env, "agent": agent, "name": agent_cfg["name"], "start": np.asarray(start), "seed": seed}


def run(p: dict[str, Any], run_dir: Path, writer: Any, evaluation: dict) -> dict[str, Any]:
    env, agent = p["env"], p["agent"]
    rng = np.random.default_rng(p["seed"])
    objective = WalkingSpeed(rng, env["duration"], push_std=env["push_std"])
    method = {k: v for k, v in agent.items() if k != "budget"}
    start = time.perf_counter()
    trace = METHODS[p["name"]](objective, to_unit(p["start"]), agent["budget"], rng, **method)
    train_seconds = time.perf_counter() - start
    for spent, estimate in zip(trace.evaluations, trace.estimates):
        if np.isfinite(estimate):
            writer.add_scalar("charts/estimated_speed", estimate, spent)
    theta = to_physical(trace.best)
    seeds = [evaluation["seed"] + i for i in range(evaluation["episodes"])]
    speeds = held_out_speeds(theta, seeds, env["duration"], env["push_std"])
    start_speeds = held_out_speeds(p["start"], seeds, env["duration"], env["push_std"])
    writer.add_scalar("eval/speed", float(np.mean(speeds)), objective.calls)
    writer.add_scalar("eval/start_speed", float(np.mean(start_speeds)), 0)
    _figures(trace, speeds, start_speeds, run_dir, p["name"], writer, evaluation, theta, env)
    steps = round(env["duration"] / 0.02)
    print("gait: " + ", ".join(f"{n}={v:.3f}" for n, v in zip(NAMES, theta)))
    return {
        "score": "held-out walking speed (m/s)", "episodes": len(seeds),
        "return_mean": float(np.mean(speeds)), "return_std": float(np.std(speeds)),
        "start_speed_mean": float(np.mean(start_speeds)), "evaluations": objective.calls,
        "env_steps": objective.calls * steps, "train_seconds": train_seconds,
        "sps": objective.calls * steps / train_seconds if train_seconds > 0 else 0.0,
        "gait": {n: float(v) for n, v in zip(NAMES, theta)},
        "trace": {"evaluations": trace.evaluations, "estimates": [None if not np.isfinite(e) else e
                                                                  for e in trace.estimates]},
    }


def _figures(trace, speeds, start_speeds, run_dir: Path, name: str, writer: Any, evaluation: dict,
             theta: np.ndarray, env: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(trace.evaluations, trace.estimates, "o-", label=f"{name}: its own estimate")
    ax.axhline(np.mean(speeds), color="C1", ls="--", label=f"found gait, held out: {np.mean(speeds):.2f} m/s")
    ax.axhline(np.mean(start_speeds), color="C2", ls=":", label=f"start gait: {np.mean(start_speeds):.2f} m/s")
    ax.set_xlabel("evaluations (walking trials)")
    ax.set_ylabel("speed (m/s)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(run_dir / "search.png", dpi=100)
    writer.add_figure("eval/search", fig, trace.evaluations[-1])
    if evaluation["video"]:
        from orbcatch.robots.drawing import write_gif
        from orbcatch.robots.quadruped import QuadrupedEnv

        frames: list = []
        walking_trial(theta, evaluation["seed"], env["duration"],
                      env=QuadrupedEnv(push_std=env["push_std"], render_mode="rgb_array"), frames=frames)
        write_gif(frames, run_dir / "gait.gif")


GAIT = Task(agents=tuple(AGENT), check=check, run=run)
