"""NFQ's outer loop: collect episode(s) -> add to D -> fit on all of D -> evaluate.

The evaluation, logging, checkpoints and ``eval.json`` are those of ``orbcatch.run.Run``,
the same as DQN's.  Every fit is timed against the size of D (``fit_log`` in ``eval.json``,
``charts/fit_seconds`` in TensorBoard): a full-batch method pays for its whole data set on
every iteration, and this is how that cost grows.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np
from omegaconf import DictConfig

from orbcatch.agents.episode_info import as_final_info
from orbcatch.agents.nfq import NFQAgent, nfq_agent
from orbcatch.agents.pattern_set import PatternSet
from orbcatch.config_checks import ConfigError

log = logging.getLogger("orbcatch")
FORMULATIONS = ("reward", "cost")
REGRESSORS = ("network", "extra_trees")


def check_nfq(cfg: DictConfig, obs_shape: tuple[int, ...]) -> None:
    a = cfg.agent
    if a.formulation not in FORMULATIONS:
        raise ConfigError(f"agent.formulation = {a.formulation!r} is unknown; allowed: {list(FORMULATIONS)}")
    for key in ("epochs", "episodes_per_iteration", "chunk"):
        if not (isinstance(a[key], int) and a[key] >= 1):
            raise ConfigError(f"agent.{key} = {a[key]!r} is out of range; allowed: an integer >= 1")
    if not 0 <= a.epsilon <= 1:
        raise ConfigError(f"agent.epsilon = {a.epsilon!r} is out of range; allowed: in [0, 1]")
    if a.hint_to_goal.patterns and (len(obs_shape) != 1 or len(a.hint_to_goal.low) != obs_shape[0]):
        raise ConfigError(f"agent.hint_to_goal needs state vectors and low/high of length {obs_shape}; "
                          "allowed: hint_to_goal.patterns=0 for pixels")
    regressor = a.get("regressor", "network")
    if regressor not in REGRESSORS:
        raise ConfigError(f"agent.regressor = {regressor!r} is unknown; allowed: {list(REGRESSORS)}")
    if regressor == "extra_trees":
        check_trees(a, obs_shape)
    if a.formulation == "cost" and not a.sigmoid_output:
        log.warning("NFQ cost formulation without a sigmoid output: Q is not kept in [0, 1]")


def check_trees(a: DictConfig, obs_shape: tuple[int, ...]) -> None:
    if len(obs_shape) != 1:
        raise ConfigError(f"agent.regressor = 'extra_trees' needs state vectors, not observations of shape "
                          f"{tuple(obs_shape)}; allowed: a state env (env.kwargs.obs_type=state, env=cartpole)")
    if a.hint_to_goal.patterns:
        raise ConfigError("agent.hint_to_goal is NFQ's (network) option; allowed: hint_to_goal.patterns=0 "
                          "with agent.regressor=extra_trees")
    t = a.trees
    for key, low in (("n_trees", 1), ("min_samples_split", 2)):
        if not (isinstance(t[key], int) and t[key] >= low):
            raise ConfigError(f"agent.trees.{key} = {t[key]!r} is out of range; allowed: an integer >= {low}")
    if not 0 < t.max_features <= 1:
        raise ConfigError(f"agent.trees.max_features = {t.max_features!r} is out of range; allowed: in (0, 1]")
    try:
        import sklearn  # noqa: F401
    except ImportError as err:
        raise ConfigError("agent.regressor = 'extra_trees' needs scikit-learn, which is not installed; "
                          "allowed: pip install 'orbcatch[trees]', or agent.regressor=network") from err


class Collector:
    """Steps one env with the agent's policy, writing every transition into D."""

    def __init__(self, cfg: DictConfig, run: Any, agent: NFQAgent, patterns: PatternSet, step: int) -> None:
        self.cfg, self.run, self.agent, self.patterns, self.step = cfg, run, agent, patterns, step
        self.env = run.env_factory()
        self.seed: int | None = cfg.seed + step  # only the first reset is seeded

    def episode(self, epsilon: float) -> int:
        """Play one episode (or until the budget ends); returns its env steps."""
        obs, _ = self.env.reset(seed=self.seed)
        self.seed, start = None, self.step
        while True:
            action = int(self.agent.act(obs[None], epsilon)[0])
            next_obs, reward, terminated, truncated, info = self.env.step(action)
            self.step += 1
            out_of_budget = self.step >= self.cfg.total_steps
            self.patterns.add(obs, action, float(reward), next_obs, bool(terminated), terminated or truncated)
            if terminated or truncated:
                self.run.log_episodes(*as_final_info([info]), self.step)
                return self.step - start
            if out_of_budget:
                self.patterns.end_episode()
                return self.step - start
            obs = next_obs


def train_nfq(cfg: DictConfig, run: Any) -> dict[str, Any]:
    a = cfg.agent
    probe = run.env_factory()
    obs_space, n_actions = probe.observation_space, int(probe.action_space.n)
    probe.close()
    check_nfq(cfg, obs_space.shape)
    agent = nfq_agent(cfg, obs_space.shape, n_actions, run.device)
    patterns = PatternSet(obs_space.shape, obs_space.dtype)
    run.log_start(agent.q_network)
    batch = "growing" if a.growing_batch else "fixed"
    if a.get("regressor", "network") == "extra_trees":
        log.info("tree-based FQI: %s formulation, %d extra-trees per action, rebuilt every fit, %s batch",
                 a.formulation, a.trees.n_trees, batch)
    else:
        log.info("NFQ: %s formulation, %d Rprop epochs per fit (%s), %s batch", a.formulation, a.epochs,
                 "warm start" if a.warm_start else "re-initialised", batch)
    collector = Collector(cfg, run, agent, patterns, run.restore(agent, patterns))
    fit_log: list[dict[str, float]] = []
    start_step, start_time = collector.step, time.perf_counter()

    def fit_and_log(step: int) -> None:
        out = agent.fit(patterns)
        fit_log.append({"iteration": agent.iterations, "env_steps": step, "patterns": out["patterns"],
                        "fit_seconds": out["fit_seconds"], "episodes": run.episodes})
        run.logger.scalars({"losses/td_loss": out["td_loss"], "losses/q_values": out["q_values"],
                            "charts/fit_seconds": out["fit_seconds"], "charts/patterns": out["patterns"]}, step)
        run.logger.scalar("charts/fit_seconds_by_patterns", out["fit_seconds"], int(out["patterns"]))
        sps = (step - start_step) / max(time.perf_counter() - start_time, 1e-9)
        run.logger.scalar("charts/SPS", sps, step)
        run.tick(step, epsilon=a.epsilon, sps=sps)

    if not a.growing_batch:  # batch mode: all data first (random actions), then the fits
        while collector.step < cfg.total_steps:
            collector.episode(1.0)
        for _ in range(a.iterations):
            fit_and_log(collector.step)
    while collector.step < cfg.total_steps:
        # --- collect: the current Q, epsilon-greedy; at least growth x |D| new patterns ----
        needed, new, episodes = max(1, int(a.growth * len(patterns))), 0, 0
        while collector.step < cfg.total_steps and (episodes < a.episodes_per_iteration or new < needed):
            random = agent.iterations == 0 or run.episodes < a.random_episodes
            new += collector.episode(1.0 if random else a.epsilon)
            episodes += 1
        # --- fit Q_{k+1} on all of D, then evaluate on the shared protocol -----------------
        fit_and_log(collector.step)
        run.maybe_evaluate(agent, collector.step, patterns)
    collector.env.close()
    seconds = np.array([f["fit_seconds"] for f in fit_log]) if fit_log else np.zeros(1)
    return run.finish(agent, collector.step, patterns, extra={
        "updates": agent.updates, "iterations": agent.iterations, "fit_seconds_total": float(seconds.sum()),
        "replay_bytes_per_transition": patterns.bytes_per_transition, "fit_log": fit_log})
