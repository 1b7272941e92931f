"""The front door for inverse RL: ``python train.py env=irl_gridworld_4x3 agent=irl_lp``.

``env.id`` names a lecture gridworld of ``orbcatch.tabular.worlds`` (its other fields are the
world's); the expert is the optimal policy of the world's true reward, and its demonstrations are
``env.demonstrations`` recorded episodes (or a file, ``env.demonstrations_file``).  ``agent.name``
picks the IRL method (``algorithms.ALGORITHMS``), which sees the model and the demonstrations,
never the reward.  The learned reward's optimal policy is then measured under the *true* reward:
its start value as a fraction of the expert's (``value_fraction``), and the project's evaluation
episodes (``return_mean``).  Writes ``eval.json``, ``reward.png`` (true vs learned) and ``tb/``.
"""

from __future__ import annotations

import inspect
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from orbcatch.errors import ConfigError
from orbcatch.irl import demonstrations as demo_io
from orbcatch.irl.algorithms import ALGORITHMS
from orbcatch.irl.display import reward_figure
from orbcatch.irl.features import one_hot_features
from orbcatch.irl.planning import optimal_policy, start_value
from orbcatch.tabular.dp import uniform_random_policy
from orbcatch.tabular.mdp import MDP
from orbcatch.tabular.runner import evaluate_greedy
from orbcatch.tabular.worlds import WORLDS, World

IRL_WORLDS = ("gridworld_4x3", "gridworld_4x4", "gridworld_qlearning", "frozen_lake", "cliff_walking")
ENV_KEYS = ("family", "id", "demonstrations", "demonstrations_file")
POSITIVE = ("penalty", "r_max", "epsilon", "lr")
COUNTS = ("max_iterations", "iterations", "horizon", "max_steps", "rows", "cols")


def _plain(node: Any) -> dict[str, Any]:
    from omegaconf import OmegaConf

    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else dict(node)


def _fields(group: str, params: dict[str, Any], fn: Any, what: str, hidden: tuple[str, ...]) -> None:
    allowed = [p for p in inspect.signature(fn).parameters if p not in hidden]
    for key, value in params.items():
        if key not in allowed:
            raise ConfigError(f"{group}.{key}: not a field of {what}; allowed fields: {', '.join(allowed)}")
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if key in POSITIVE and not (number and value > 0):
            raise ConfigError(f"{group}.{key} = {value!r}: must be a number > 0")
        if key == "margin" and not (number and value >= 0):
            raise ConfigError(f"{group}.margin = {value!r}: must be a number >= 0 (0: the paper's LP)")
        if key == "causal" and not isinstance(value, bool):
            raise ConfigError(f"{group}.causal = {value!r}: allowed values are true, false")
        if key in COUNTS and not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise ConfigError(f"{group}.{key} = {value!r}: must be a positive integer")


def validate(cfg: Any) -> tuple[str, dict[str, Any], str, dict[str, Any], dict[str, Any]]:
    """Names, fields and the demonstrations' source, before any work; returns
    (algorithm, its params, world, its params, the env's demonstration keys)."""
    agent_cfg, env_cfg = _plain(cfg.agent), _plain(cfg.env)
    name, world = agent_cfg.get("name"), env_cfg.get("id")
    if name not in ALGORITHMS:
        raise ConfigError(f"agent.name = {name!r}: allowed IRL methods are {', '.join(ALGORITHMS)}")
    if world not in IRL_WORLDS:
        raise ConfigError(f"env.id = {world!r}: allowed worlds for inverse RL are {', '.join(IRL_WORLDS)}")
    params = {k: v for k, v in agent_cfg.items() if k not in ("family", "name")}
    _fields("agent", params, ALGORITHMS[name], f"IRL method {name}", ("mdp", "phi", "demos"))
    gamma = params.get("gamma", 0.99)
    if not (isinstance(gamma, (int, float)) and 0 < gamma < 1):
        raise ConfigError(f"agent.gamma = {gamma!r}: inverse RL here needs 0 < gamma < 1 (discounted feature "
                          "expectations, (I - gamma P)^-1 of LP IRL)")
    world_params = {k: v for k, v in env_cfg.items() if k not in ENV_KEYS}
    _fields("env", world_params, WORLDS[world], f"world {world}", ("gamma",))
    source = {k: env_cfg.get(k) for k in ("demonstrations", "demonstrations_file")}
    n = source["demonstrations"]
    if source["demonstrations_file"] is None and not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
        raise ConfigError(f"env.demonstrations = {n!r}: inverse RL needs demonstrations; allowed: an integer >= 1 "
                          "(expert episodes to record), or env.demonstrations_file=<a .npz of them>")
    return name, params, world, world_params, source


def get_demonstrations(world: World, world_name: str, expert: np.ndarray, source: dict[str, Any], seed: int,
                       max_steps: int) -> demo_io.Demonstrations:
    mdp = world.mdp
    if source["demonstrations_file"] is not None:
        demos = demo_io.load(source["demonstrations_file"])
    else:
        demos = demo_io.record(world.make_env(False), expert, int(source["demonstrations"]), seed, world_name,
                               max_steps)
    demo_io.check_matches(demos, world_name, mdp.n_states, mdp.n_actions)
    return demos


def measure(mdp: MDP, expert: np.ndarray, reward: np.ndarray) -> dict[str, Any]:
    """The learned reward's optimal policy under the true reward: start values and their ratios."""
    learned = optimal_policy(mdp, reward)
    v_expert, v_learned = start_value(mdp, expert), start_value(mdp, learned)
    v_random = start_value(mdp, uniform_random_policy(mdp))
    live = ~mdp.terminal
    return {"policy": learned, "expert_value": v_expert, "learned_value": v_learned, "random_value": v_random,
            "value_fraction": v_learned / v_expert if v_expert != 0 else float("nan"),
            "normalised_value": (v_learned - v_random) / (v_expert - v_random) if v_expert != v_random else 1.0,
            "policy_agreement": float((learned[live] == expert[live]).mean())}


def run_irl(cfg: Any, run_dir: Path | str) -> dict[str, Any]:
    """Learn a reward from the expert's demonstrations; write and return the summary (``eval.json``)."""
    name, params, world_name, world_params, source = validate(cfg)
    seed = int(cfg.get("seed", 0) or 0)
    eval_cfg = cfg.get("eval", None) or {}
    eval_episodes, eval_seed = int(eval_cfg.get("episodes", 100)), int(eval_cfg.get("seed", 1_000_000))
    gamma = float(params.get("gamma", 0.99))
    try:
        world = WORLDS[world_name](gamma, **world_params)
    except ValueError as err:
        raise ConfigError(str(err)) from err
    mdp = world.mdp
    max_steps = int(world_params.get("max_steps", inspect.signature(WORLDS[world_name]).parameters["max_steps"].default))
    expert = optimal_policy(mdp)
    demos = get_demonstrations(world, world_name, expert, source, seed, max_steps)
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)  # after every check: a refused run leaves no directory

    phi = one_hot_features(mdp.n_states, mdp.terminal)
    start = time.perf_counter()
    reward, progress = ALGORITHMS[name](mdp, phi, demos, **params)
    wall = time.perf_counter() - start
    scores = measure(mdp, expert, reward)
    evaluation = evaluate_greedy(world, scores["policy"], eval_episodes, eval_seed)
    summary: dict[str, Any] = {
        "agent": name, "env": world_name, "seed": seed, "demonstrations": len(demos),
        "demonstration_steps": int(sum(len(a) for _, a in demos.trajectories)),
        **{k: v for k, v in evaluation.items() if k != "scores"},
        **{k: v for k, v in scores.items() if k != "policy"}, "wall_seconds": wall, "gamma": gamma,
        "env_steps": 0, "reward": np.round(reward, 6).tolist(), "learned_policy": scores["policy"].tolist(),
        "expert_policy": expert.tolist(),
    }
    print(f"{name} on {world_name} from {len(demos)} demonstrations: learned reward's policy = "
          f"{summary['value_fraction']:.3f} of the expert's value ({summary['learned_value']:.3f} vs "
          f"{summary['expert_value']:.3f}), agrees in {summary['policy_agreement']:.0%} of states; "
          f"{eval_episodes} evaluation episodes: {summary['return_mean']:.3f}; {wall:.3f} s")

    true_reward = mdp.expected_reward.mean(axis=1)
    fig = reward_figure(true_reward, expert, np.where(mdp.terminal, 0.0, reward), scores["policy"], world.layout,
                        mdp.terminal, f"{name} on {world_name}, {len(demos)} demonstrations")
    fig.savefig(run_dir / "reward.png", dpi=100)
    _log_tensorboard(run_dir, progress, summary, fig, {"agent": name, "env": world_name, **params, **world_params})
    with open(run_dir / "eval.json", "w") as f:
        json.dump(summary, f, indent=1)
    return summary


def _log_tensorboard(run_dir: Path, progress: dict[str, list[float]], summary: dict[str, Any], fig: Any,
                     hparams: dict[str, Any]) -> None:
    from torch.utils.tensorboard import SummaryWriter

    writer = SummaryWriter(str(run_dir / "tb"))
    writer.add_text("hyperparameters", "|param|value|\n|-|-|\n" + "\n".join(f"|{k}|{v}|" for k, v in hparams.items()))
    for tag, values in progress.items():
        for i, value in enumerate(values):
            writer.add_scalar(f"irl/{tag}", value, i)
    for key in ("value_fraction", "normalised_value", "policy_agreement", "return_mean"):
        writer.add_scalar(f"eval/{key}", summary[key], summary["demonstrations"])
    writer.add_figure("eval/reward", fig, summary["demonstrations"])
    writer.close()
