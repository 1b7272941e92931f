"""``env=robot_car agent=robot_pegasus_steering``: [Michels05] end to end.

1. fit the depth regression on ``agent.views`` random views (R^2 and RMSE of log depth reported);
2. PEGASUS random hill climbing of the six steering parameters from the hand-written ones, on
   ``agent.scenarios`` fixed forests (``agent.noise: fresh``: new forests every evaluation);
3. the found and the hand-written policy drive ``eval.episodes`` held-out forests (seeds
   ``eval.seed + i``): mean distance and time to collision.  ``eval.json``: ``return_mean`` = the
   found policy's mean distance (m); ``car.png``: both policies' paths through one held-out forest.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from orbcatch.errors import ConfigError
from orbcatch.robots.obstacle import (
    HAND_WRITTEN,
    HIGH,
    LOW,
    DepthRegression,
    draw_scenarios,
    drive,
    scenario_value,
)
from orbcatch.robots.pegasus import check_scenarios, random_hill_climbing
from orbcatch.robots.runner import Task, fields, number

ENV = {"density": 1.5, "seconds": 10.0}
AGENT = {"scenarios": 8, "budget": 40, "sigma": 0.1, "noise": "pegasus", "views": 400}
NAMES = ("sigma_smoothing", "evasive_threshold_m", "max_steer_change", "w_steer", "w_sides", "evasive_throttle")


def check(env_cfg: dict, agent_cfg: dict, seed: int) -> dict[str, Any]:
    env, agent = fields("env", env_cfg, ENV), fields("agent", agent_cfg, AGENT)
    number("env.density", env["density"], 0.0, 5.0, low_inclusive=False)
    number("env.seconds", env["seconds"], 0.5, 120.0)
    check_scenarios(agent["scenarios"])
    number("agent.budget", agent["budget"], 1, 100_000, integer=True)
    number("agent.views", agent["views"], 10, 100_000, integer=True)
    number("agent.sigma", agent["sigma"], 0.0, 1.0, low_inclusive=False)
    if agent["noise"] not in ("pegasus", "fresh"):
        raise ConfigError(f"agent.noise = {agent['noise']!r}; allowed: pegasus, fresh")
    return {"env": env, "agent": agent, "seed": seed}


def run(p: dict[str, Any], run_dir: Path, writer: Any, evaluation: dict) -> dict[str, Any]:
    env, agent, seed = p["env"], p["agent"], p["seed"]
    rng = np.random.default_rng(seed)
    depth = DepthRegression(agent["views"], seed, env["density"])
    writer.add_scalar("depth/r2_log_depth", depth.r2, 0)
    fixed = draw_scenarios(agent["scenarios"], env["seconds"], rng, env["density"])

    def J(u: np.ndarray) -> float:
        scenarios = fixed if agent["noise"] == "pegasus" else draw_scenarios(agent["scenarios"], env["seconds"], rng,
                                                                              env["density"])
        return scenario_value(u, depth, scenarios, env["seconds"])

    start = time.perf_counter()
    u0 = (HAND_WRITTEN - LOW) / (HIGH - LOW)
    path = random_hill_climbing(J, u0, agent["budget"], rng, sigma=agent["sigma"])
    train_seconds = time.perf_counter() - start
    theta = LOW + path[-1][1] * (HIGH - LOW)
    held_out = [draw_scenarios(1, env["seconds"], np.random.default_rng(evaluation["seed"] + i), env["density"])[0]
                for i in range(evaluation["episodes"])]
    runs = {"found": [drive(theta, depth, *sc, env["seconds"]) for sc in held_out],
            "hand_written": [drive(HAND_WRITTEN, depth, *sc, env["seconds"]) for sc in held_out]}
    table = {name: {k: float(np.mean([r[k] for r in rs])) for k in ("distance", "time", "crashed")}
             for name, rs in runs.items()}
    for name, row in table.items():
        writer.add_scalar(f"eval/distance_{name}", row["distance"], agent["budget"])
        print(f"{name:14s} mean distance {row['distance']:.1f} m, time to collision {row['time']:.1f} s "
              f"(runs end at {env['seconds']} s), crashed {row['crashed']:.0%}")
    _figure(theta, depth, held_out[0], env["seconds"], run_dir, writer)
    distances = [r["distance"] for r in runs["found"]]
    return {
        "score": "mean distance before a crash on held-out forests (m)", "episodes": len(held_out),
        "return_mean": float(np.mean(distances)), "return_std": float(np.std(distances)),
        "runs": table, "policy": {n: float(v) for n, v in zip(NAMES, theta)},
        "hand_written": {n: float(v) for n, v in zip(NAMES, HAND_WRITTEN)},
        "depth_regression": {"r2_log_depth": depth.r2, "rmse_log_depth": depth.rmse_log, "views": agent["views"]},
        "evaluations": path[-1][0], "train_seconds": train_seconds,
        "env_steps": path[-1][0] * agent["scenarios"] * round(env["seconds"] / 0.1),
    }


def _figure(theta: np.ndarray, depth: DepthRegression, scenario: tuple, seconds: float, run_dir: Path,
            writer: Any) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from orbcatch.robots.car import CarEnv
    from orbcatch.robots.obstacle import SteeringPolicy

    trees, heading, xi = scenario
    fig, ax = plt.subplots(figsize=(5, 5))
    for name, params, colour in (("found", theta, "C1"), ("hand-written", HAND_WRITTEN, "C0")):
        env, policy = CarEnv(), SteeringPolicy(params, depth)
        env.reset(options={"trees": trees, "heading": heading, "xi": xi})
        xs = [(0.0, 0.0)]
        for _ in range(round(seconds / 0.1)):
            _, _, crashed, _, info = env.step(policy(env.cues))
            xs.append((info["x"], info["y"]))
            if crashed:
                break
        xs = np.array(xs)
        ax.plot(xs[:, 0], xs[:, 1], colour, label=f"{name}{' (crash)' if crashed else ''}")
    near = trees[np.hypot(trees[:, 0], trees[:, 1]) < 5 * seconds + 5]
    for x, y, r in near:
        ax.add_patch(plt.Circle((x, y), r, color="green", alpha=0.5))
    ax.set_aspect("equal")
    ax.set_xlim(-5 * seconds, 5 * seconds)
    ax.set_ylim(-5 * seconds, 5 * seconds)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(run_dir / "car.png", dpi=100)
    writer.add_figure("eval/paths", fig, 0)


CAR = Task(agents=("pegasus_steering",), check=check, run=run)
