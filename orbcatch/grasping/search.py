"""Grasp search with the three-finger hand (lecture 000, "Grasping mit RL: Barrett-Hand" to
"Reinforcement Learning vs. Brute Force"): find as many suitable grasps as possible, efficiently.

* :func:`learn_grasps` -- TD(lambda) control (``td_control.py``) on ``GraspEnv``, with or without the
  automatic value cutoff; logs per episode the distinct stable grasps found so far, the simulated
  grasp trials so far and the Q-table's size (the slides' "found grasps / episodes" and "memory usage").
* :func:`brute_force` -- every grasp pose of the grid once, in a seeded random order: the distinct
  stable grasps found after each trial (the slides' comparison "grasps found per simulated trial").

A grasp is *stable* when its wrench-space quality is positive (force closure); it is distinct by its
pose ``(ix, iy, i_theta, i_spread)``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from orbcatch.grasping.env import GraspEnv
from orbcatch.grasping.td_control import TDLambdaControl


@dataclass
class SearchLog:
    found: list[int] = field(default_factory=list)        # distinct stable grasps after each episode
    trials: list[int] = field(default_factory=list)       # grasp trials after each episode
    table_size: list[int] = field(default_factory=list)   # Q entries after each episode
    returns: list[float] = field(default_factory=list)
    grasps: dict[tuple, float] = field(default_factory=dict)  # stable pose -> quality

    def found_after_trials(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.trials), np.asarray(self.found)


def learn_grasps(env: GraspEnv, learner: TDLambdaControl, episodes: int, rng: np.random.Generator,
                 seed: int = 0, max_steps: int = 30) -> SearchLog:
    """``episodes`` episodes of grasp search; episode k starts from ``reset(seed=seed + k)``."""
    log = SearchLog()
    for k in range(episodes):
        out = learner.episode(env, rng, seed=seed + k, max_steps=max_steps)
        info = out["info"]
        if info.get("stable"):
            log.grasps[info["grasp"]] = info["quality"]
        log.found.append(len(log.grasps))
        log.trials.append(env.trials)
        log.table_size.append(learner.table.size)
        log.returns.append(out["return"])
    return log


def all_poses(env: GraspEnv) -> list[tuple[int, int, int, int]]:
    r = range(-env.n_xy, env.n_xy + 1)
    return list(itertools.product(r, r, range(env.n_theta), range(env.n_spread)))


def brute_force(env: GraspEnv, rng: np.random.Generator, max_trials: int | None = None) -> SearchLog:
    """Try every pose once in a random order; ``found`` and ``trials`` are logged per trial."""
    env.reset(seed=0)
    poses = all_poses(env)
    order = rng.permutation(len(poses))[:max_trials]
    log = SearchLog()
    for i in order:
        env.pose[:] = poses[i]
        result = env.execute()
        if result.quality > 0:
            log.grasps[tuple(int(v) for v in env.pose)] = result.quality
        log.found.append(len(log.grasps))
        log.trials.append(env.trials)
    return log


def found_at(log: SearchLog, trials: int) -> int:
    """Distinct stable grasps found within the first ``trials`` simulated trials."""
    t, f = log.found_after_trials()
    i = np.searchsorted(t, trials, side="right")
    return int(f[i - 1]) if i > 0 else 0


def greedy_return(env: GraspEnv, learner: TDLambdaControl, episodes: int, seed: int, max_steps: int) -> list[float]:
    """The greedy policy's returns (no learning, epsilon = 0) from ``reset(seed=seed + k)``."""
    rng = np.random.default_rng(seed)
    returns = []
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        ret = 0.0
        for _ in range(max_steps):
            obs, r, terminated, truncated, _ = env.step(learner.table.greedy(tuple(int(v) for v in obs), rng))
            ret += r
            if terminated or truncated:
                break
        returns.append(ret)
    return returns


def run_search(env_kwargs: dict, params: dict, seed: int, eval_episodes: int, eval_seed: int):
    """The grasp-search run behind ``agent=grasp_search``: learn with (or without) the cutoff; with
    ``compare`` also the other variant and brute force on the same number of trials."""
    from orbcatch.grasping.display import closing_frames, line_figure
    from orbcatch.grasping.outcome import Outcome

    episodes, max_steps = params["episodes"], params["max_steps"]

    def learner_for(env: GraspEnv, cutoff: bool) -> TDLambdaControl:
        return TDLambdaControl(env.action_space.n, alpha=params["alpha"], gamma=params["gamma"],
                               lambda_=params["lambda_"], epsilon=params["epsilon"], method=params["method"],
                               trace=params["trace"], cutoff_beta=params["beta"] if cutoff else None,
                               cutoff_actions=(env.actions.index("grasp"),))

    env = GraspEnv(**env_kwargs)
    learner = learner_for(env, params["cutoff"])
    log = learn_grasps(env, learner, episodes, np.random.default_rng(seed), seed=seed, max_steps=max_steps)
    label = f"{params['method']}(lambda){' + AVC' if params['cutoff'] else ''}"
    out = Outcome({})
    out.log_series("charts/episodic_return", log.returns)
    out.log_series("charts/grasps_found", log.found)
    out.log_series("charts/table_size", log.table_size)
    out.log_series("charts/grasp_trials", log.trials)
    returns = greedy_return(GraspEnv(**env_kwargs), learner, eval_episodes, eval_seed, max_steps)
    best = sorted(log.grasps, key=log.grasps.get, reverse=True)
    summary = {"experiment": "grasp_search", "learner": label, "episodes": eval_episodes,
               "return_mean": float(np.mean(returns)), "return_std": float(np.std(returns)),
               "train_episodes": episodes, "grasps_found": log.found[-1], "grasp_trials": log.trials[-1],
               "simulations": env.simulations, "table_size": log.table_size[-1], "table_states": learner.table.n_states,
               "removed_by_cutoff": learner.table.removed,
               "best_quality": float(log.grasps[best[0]]) if best else 0.0, "n_poses": len(all_poses(env))}
    x = list(range(1, episodes + 1))
    lines_found, lines_size, lines_trials = {label: (x, log.found)}, {label: (x, log.table_size)}, {label: log.found_after_trials()}
    if params["compare"]:
        other_env = GraspEnv(**env_kwargs)
        other = learner_for(other_env, not params["cutoff"])
        other_log = learn_grasps(other_env, other, episodes, np.random.default_rng(seed), seed=seed, max_steps=max_steps)
        other_label = f"{params['method']}(lambda){' + AVC' if not params['cutoff'] else ''}"
        brute = brute_force(GraspEnv(**env_kwargs), np.random.default_rng(seed), max_trials=max(log.trials[-1], 1))
        lines_found[other_label], lines_size[other_label] = (x, other_log.found), (x, other_log.table_size)
        lines_trials[other_label] = other_log.found_after_trials()
        lines_trials["brute force"] = brute.found_after_trials()
        trials = log.trials[-1]
        summary["compare"] = {
            other_label: {"grasps_found": other_log.found[-1], "grasp_trials": other_log.trials[-1],
                          "table_size": other_log.table_size[-1], "found_within_trials": found_at(other_log, trials)},
            "brute force": {"found_within_trials": found_at(brute, trials), "grasp_trials": trials},
            "trials": trials}
    obj = env_kwargs.get("object", "mug")
    out.figures["search"] = line_figure([
        {"title": "distinct stable grasps found", "xlabel": "episode", "ylabel": "grasps", "lines": lines_found},
        {"title": "memory used", "xlabel": "episode", "ylabel": "Q-table entries", "lines": lines_size},
        {"title": "grasps per simulated trial", "xlabel": "grasp trials", "ylabel": "grasps", "lines": lines_trials},
    ], title=f"grasp search on the {obj} ({env_kwargs.get('hand', 'barrett')} hand)")
    out.frames = closing_frames(env, best[:6]) if best else []
    out.summary = summary
    return out
