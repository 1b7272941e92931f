"""The one evaluation protocol, shared by every agent (DQN, NFQ, SB3 DQN, the tabular ones).

Episodes on a separate env, seeds ``seed, seed + 1, ...`` (the same for every agent and
every evaluation), actions from ``policy(obs_batch) -> actions``.  The score of an episode
is the **unshaped game score** for OrbCatch (``info["game_score"]``) and the env's own
return otherwise (``RecordEpisodeStatistics``), so shaping never flatters a result.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

Policy = Callable[[np.ndarray], np.ndarray]


def episode_score(info: dict[str, Any]) -> float:
    """Unshaped game score (OrbCatch) or the env's own return, from an episode's last info."""
    if "game_score" in info:
        return float(info["game_score"])
    return float(info["episode"]["r"])


def evaluate(policy: Policy, make_eval_env: Callable[..., gym.Env], episodes: int, seed: int,
             video: bool = False, on_step: Callable[[np.ndarray, int], None] | None = None) -> dict[str, Any]:
    """Run ``episodes`` episodes; returns the figures of ``eval.json`` (and frames if ``video``).

    ``make_eval_env(render_mode)`` builds the env with the run's own preprocessing.
    ``on_step(obs, action)`` lets a debugging tool see what the policy saw.
    """
    scores, lengths, catches, misses, frames = [], [], 0, 0, []
    env = make_eval_env("rgb_array" if video else None)
    for episode in range(episodes):
        obs, info = env.reset(seed=seed + episode)
        done, length = False, 0
        while not done:
            action = int(policy(obs[None])[0])
            if on_step is not None:
                on_step(obs, action)
            if video and episode == 0:
                frames.append(env.render())
            obs, _, terminated, truncated, info = env.step(action)
            done, length = terminated or truncated, length + 1
        scores.append(episode_score(info))
        lengths.append(length)
        catches += info.get("catches", 0)
        misses += info.get("misses", 0)
    env.close()
    result: dict[str, Any] = {
        "episodes": episodes,
        "return_mean": float(np.mean(scores)),
        "return_std": float(np.std(scores)),
        "return_min": float(np.min(scores)),
        "return_max": float(np.max(scores)),
        "length_mean": float(np.mean(lengths)),
        "scores": [float(s) for s in scores],
    }
    if "game_score" in info:
        result["catch_rate"] = catches / max(catches + misses, 1)
        result["catches"], result["misses"] = int(catches), int(misses)
    if video:
        result["frames"] = frames
    return result
