"""``env=robot_crawler agent=robot_crawler_q_learning``: lecture 002's crawling robot learns to crawl.

Tabular Q-learning (``orbcatch.tabular.control.q_learning``, the lectures' own learner) over the
discretised joint angles, for ``agent.episodes`` episodes of ``agent.episode_moves`` moves;
then the greedy policy and the hand-written gait (``crawler.hand_written_gait``) each crawl
``eval.episodes`` x ``eval_moves`` moves from the start states of seeds ``eval.seed + i``.
``eval.json``: ``return_mean`` = the greedy policy's distance per move (cm), beside the hand-written
gait's; the learned Q-table in the slide's layout (rows = states, columns 1st UP, 1st, 2nd UP,
2nd); ``crawler.png`` (learning curve), ``crawler.gif`` (the greedy policy crawling).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from orbcatch.robots.crawler import CrawlerEnv, hand_written_gait
from orbcatch.robots.runner import Task, fields, number
from orbcatch.tabular.control import q_learning
from orbcatch.tabular.exploration import LearningRate, epsilon_greedy

ENV = {"n_angles": 4, "move_seconds": 0.3}
AGENT = {"episodes": 20, "episode_moves": 100, "gamma": 0.9, "alpha": 0.5, "epsilon": 0.2, "eval_moves": 48}


def check(env_cfg: dict, agent_cfg: dict, seed: int) -> dict[str, Any]:
    env, agent = fields("env", env_cfg, ENV), fields("agent", agent_cfg, AGENT)
    number("env.n_angles", env["n_angles"], 2, 12, integer=True)
    number("env.move_seconds", env["move_seconds"], 0.05, 2.0)
    for key in ("episodes", "episode_moves", "eval_moves"):
        number(f"agent.{key}", agent[key], 1, 100_000, integer=True)
    number("agent.gamma", agent["gamma"], 0.0, 1.0, low_inclusive=True)
    number("agent.alpha", agent["alpha"], 0.0, 1.0, low_inclusive=False)
    number("agent.epsilon", agent["epsilon"], 0.0, 1.0)
    return {"env": env, "agent": agent, "seed": seed}


def crawl(policy, env: CrawlerEnv, seed: int, moves: int) -> float:
    """Distance per move (cm) of ``policy(state, k) -> action`` over ``moves`` moves."""
    s, _ = env.reset(seed=seed)
    total = 0.0
    for k in range(moves):
        s, r, _, _, _ = env.step(policy(s, k))
        total += r
    return total / moves


def run(p: dict[str, Any], run_dir: Path, writer: Any, evaluation: dict) -> dict[str, Any]:
    env_cfg, agent = p["env"], p["agent"]
    rng = np.random.default_rng(p["seed"])
    env = gym.wrappers.TimeLimit(CrawlerEnv(**env_cfg), agent["episode_moves"])
    start = time.perf_counter()
    result = q_learning(env, episodes=agent["episodes"], gamma=agent["gamma"], alpha=LearningRate(agent["alpha"]),
                        explorer=epsilon_greedy(agent["epsilon"]), rng=rng)
    train_seconds = time.perf_counter() - start
    Q = result.q
    step = 0
    for ret, length in zip(result.episode_returns, result.episode_lengths):
        step += length
        writer.add_scalar("charts/cm_per_move", ret / length, step)
    seeds = [evaluation["seed"] + i for i in range(evaluation["episodes"])]
    cycle = hand_written_gait(env_cfg["n_angles"])
    plain_env = CrawlerEnv(**env_cfg)
    greedy = [crawl(lambda s, k: int(np.argmax(Q[s])), plain_env, s, agent["eval_moves"]) for s in seeds]
    hand = [crawl(lambda s, k: cycle[k % len(cycle)], plain_env, s, agent["eval_moves"]) for s in seeds]
    writer.add_scalar("eval/cm_per_move", float(np.mean(greedy)), step)
    writer.add_scalar("eval/hand_written_cm_per_move", float(np.mean(hand)), step)
    print(f"greedy Q policy {np.mean(greedy):.3f} cm/move, hand-written gait {np.mean(hand):.3f} cm/move")
    _figures(result, hand, run_dir, evaluation, Q, env_cfg, agent)
    return {
        "score": "distance per move of the greedy policy (cm)", "episodes": len(seeds),
        "return_mean": float(np.mean(greedy)), "return_std": float(np.std(greedy)),
        "hand_written_gait": float(np.mean(hand)), "env_steps": int(result.env_steps),
        "train_seconds": train_seconds, "q_table": np.round(Q, 2).tolist(),
        "q_columns": ["1st UP", "1st", "2nd UP", "2nd"],
        "train_cm_per_move": [r / n for r, n in zip(result.episode_returns, result.episode_lengths)],
    }


def _figures(result, hand, run_dir: Path, evaluation: dict, Q: np.ndarray, env_cfg: dict, agent: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(np.arange(1, len(result.episode_returns) + 1),
            [r / n for r, n in zip(result.episode_returns, result.episode_lengths)], "o-",
            label=f"Q-learning (epsilon = {agent['epsilon']}), training episodes")
    ax.axhline(np.mean(hand), color="C2", ls="--", label="hand-written gait")
    ax.set_xlabel("episode")
    ax.set_ylabel("cm per move")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(run_dir / "crawler.png", dpi=100)
    if evaluation["video"]:
        from orbcatch.robots.drawing import write_gif

        env = CrawlerEnv(**env_cfg, render_mode="rgb_array")
        env.frames = []
        crawl(lambda s, k: int(np.argmax(Q[s])), env, evaluation["seed"], 24)
        write_gif(env.frames, run_dir / "crawler.gif", fps=10)


CRAWLER = Task(agents=("crawler_q_learning",), check=check, run=run)
