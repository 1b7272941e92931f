"""NFQ's outer loop: collect episode(s) -> add to D -> fit on all of D -> evaluate.

The evaluation, logging, checkpoints and ``eval.json`` are those of the run context (``orbcatch/experiment/context.py``),
the same as DQN's.  Every fit is timed against the size of D (``fit_log`` in ``eval.json``,
``charts/fit_seconds`` in TensorBoard): a full-batch method pays for its whole data set on
every iteration, and this is how that cost grows.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np

from orbcatch.experiment.context import RunContext
from orbcatch.experiment.episode_info import as_final_info
from orbcatch.fitted_q.build import check_nfq, nfq_agent
from orbcatch.fitted_q.nfq import NFQAgent
from orbcatch.fitted_q.pattern_set import PatternSet

log = logging.getLogger("orbcatch")
class Collector:
    """Steps one env with the agent's policy, writing every transition into D."""

    def __init__(self, ctx: RunContext, agent: NFQAgent, patterns: PatternSet, step: int) -> None:
        self.cfg, self.ctx, self.agent, self.patterns, self.step = ctx.cfg, ctx, agent, patterns, step
        self.env = ctx.env_factory()
        self.seed: int | None = ctx.cfg.seed + step  # only the first reset is seeded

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
                self.ctx.log_episodes(*as_final_info([info]), self.step)
                return self.step - start
            if out_of_budget:
                self.patterns.end_episode()
                return self.step - start
            obs = next_obs


def train_nfq(ctx: RunContext) -> dict[str, Any]:
    cfg, a = ctx.cfg, ctx.cfg.agent
    probe = ctx.env_factory()
    obs_space, n_actions = probe.observation_space, int(probe.action_space.n)
    probe.close()
    check_nfq(cfg, obs_space.shape)
    agent = nfq_agent(cfg, obs_space.shape, n_actions, ctx.device)
    patterns = PatternSet(obs_space.shape, obs_space.dtype)
    ctx.log_start(agent.q_network)
    batch = "growing" if a.growing_batch else "fixed"
    if a.get("regressor", "network") == "extra_trees":
        log.info("tree-based FQI: %s formulation, %d extra-trees per action, rebuilt every fit, %s batch",
                 a.formulation, a.trees.n_trees, batch)
    else:
        log.info("NFQ: %s formulation, %d Rprop epochs per fit (%s), %s batch", a.formulation, a.epochs,
                 "warm start" if a.warm_start else "re-initialised", batch)
    ctx.keep_memory = True  # D is all the method learns from: every checkpoint keeps it
    collector = Collector(ctx, agent, patterns, ctx.restore(agent, patterns))
    if (ctx.resume_state or {}).get("envs"):  # the env as it was: it goes on with its own stream
        ctx.restore_envs(collector.env, None)
        collector.seed = None
    fit_log: list[dict[str, float]] = ctx.loop_state({"fit_log": []})["fit_log"]
    start_step, start_time = collector.step, time.perf_counter()

    def fit_and_log(step: int) -> None:
        out = agent.fit(patterns)
        fit_log.append({"iteration": agent.iterations, "env_steps": step, "patterns": out["patterns"],
                        "fit_seconds": out["fit_seconds"], "episodes": ctx.record.episodes})
        ctx.logger.scalars({"losses/td_loss": out["td_loss"], "losses/q_values": out["q_values"],
                            "charts/fit_seconds": out["fit_seconds"], "charts/patterns": out["patterns"]}, step)
        ctx.logger.scalar("charts/fit_seconds_by_patterns", out["fit_seconds"], int(out["patterns"]))
        sps = (step - start_step) / max(time.perf_counter() - start_time, 1e-9)
        ctx.logger.scalar("charts/SPS", sps, step)
        ctx.tick(step, epsilon=a.epsilon, sps=sps)

    if not a.growing_batch:  # batch mode: all data first (random actions), then the fits
        while collector.step < cfg.total_steps:
            collector.episode(1.0)
        for _ in range(a.iterations - agent.iterations):  # a resumed run: the fits it has not made
            fit_and_log(collector.step)
            ctx.maybe_evaluate(agent, collector.step, patterns, collector.env, fit_log=fit_log)
    while collector.step < cfg.total_steps:
        # --- collect: the current Q, epsilon-greedy; at least growth x |D| new patterns ----
        needed, new, episodes = max(1, int(a.growth * len(patterns))), 0, 0
        while collector.step < cfg.total_steps and (episodes < a.episodes_per_iteration or new < needed):
            random = agent.iterations == 0 or ctx.record.episodes < a.random_episodes
            new += collector.episode(1.0 if random else a.epsilon)
            episodes += 1
        # --- fit Q_{k+1} on all of D, then evaluate on the shared protocol -----------------
        fit_and_log(collector.step)
        ctx.maybe_evaluate(agent, collector.step, patterns, collector.env, fit_log=fit_log)
    collector.env.close()
    seconds = np.array([f["fit_seconds"] for f in fit_log]) if fit_log else np.zeros(1)
    return ctx.finish(agent, collector.step, patterns, extra={
        "updates": agent.updates, "iterations": agent.iterations, "fit_seconds_total": float(seconds.sum()),
        "replay_bytes_per_transition": patterns.bytes_per_transition, "fit_log": fit_log}, loop={"fit_log": fit_log})
