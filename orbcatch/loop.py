"""The online training loop of DQN, top to bottom: collect -> store -> learn -> sync -> log.

One loop for every online agent of the project; evaluation, checkpoints and the run
directory are handled by ``orbcatch.run.Run`` so that all agents share them.
"""

from __future__ import annotations

import time
from types import SimpleNamespace
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch import builders, extensions
from orbcatch.curriculum import Curriculum
from orbcatch.run import Run, TrainingDiverged


def linear_schedule(start: float, end: float, duration: int, t: int) -> float:
    """epsilon_t = start + (end - start) * min(t / duration, 1)  (the slide's decaying epsilon)."""
    return start + (end - start) * min(t / max(duration, 1), 1.0)


def train_dqn(cfg: DictConfig, run: Run) -> dict[str, Any]:
    # plain attributes: a DictConfig lookup costs ~20 us, a third of a CartPole env step
    a, n_envs, total_steps = SimpleNamespace(**OmegaConf.to_container(cfg.agent, resolve=True)), cfg.num_envs, cfg.total_steps
    curriculum = Curriculum(cfg) if cfg.get("curriculum") else None
    if curriculum is not None:
        curriculum.resume(run.history)  # a resumed run: its evaluations so far
        run.env_factory = builders.env_factory(curriculum.config())
        run.eval_tags["level"] = curriculum.level
    envs = builders.vector_env(run.env_factory, n_envs)
    obs_space, n_actions = envs.single_observation_space, int(envs.single_action_space.n)
    agent = builders.dqn_agent(cfg, obs_space.shape, n_actions, run.device)
    explore = extensions.build_exploration(cfg)  # None: the agent's own epsilon-greedy
    extensions.check_plugins(cfg, run.env_factory, agent.q_network, explore, n_actions)
    memory = builders.replay_memory(cfg, obs_space, n_envs)
    run.log_start(agent.q_network, memory)
    global_step = run.restore(agent, memory)
    obs, _ = envs.reset(seed=cfg.seed + global_step)
    exploration_steps = int(a.exploration_fraction * total_steps)
    next_update = max(a.learning_starts, global_step) + a.train_freq
    next_sync = global_step + a.target_update_interval
    start_step, start_time, last, next_log = global_step, time.perf_counter(), {}, agent.updates + 100

    while global_step < total_steps:
        # --- collect: epsilon-greedy on the online network (or the exploration plug-in) ---
        epsilon = linear_schedule(a.initial_epsilon, a.final_epsilon, exploration_steps, global_step)
        if explore is None:
            actions = agent.act(obs, epsilon)
        else:  # a plug-in policy (orbcatch.extensions.ExplorationPolicy)
            actions = np.asarray(explore(agent.q_values(obs), global_step, agent.rng))
            epsilon = getattr(explore, "epsilon", epsilon)
        next_obs, rewards, terminated, truncated, infos = envs.step(actions)
        # --- store: the *final* observation of an ended episode, not the reset one ---------
        real_next = next_obs
        if "_final_obs" in infos:
            real_next = next_obs.copy()
            for i in np.flatnonzero(infos["_final_obs"]):
                real_next[i] = infos["final_obs"][i]
            run.log_episodes(infos["final_info"], infos["_final_info"], global_step + n_envs)
        memory.add(obs, actions, rewards, real_next, terminated, truncated)
        obs = next_obs
        global_step += n_envs

        # --- learn: gradient_steps updates every train_freq env steps ----------------------
        if global_step >= next_update:
            next_update += a.train_freq
            beta = linear_schedule(a.per_beta0, 1.0, total_steps, global_step)
            burst = 1 if a.prioritized else a.gradient_steps  # PER: priorities change between updates
            for _ in range(a.gradient_steps // burst):
                batch = memory.sample(a.batch_size * burst, beta)
                last = agent.update_many(batch, burst)
                if not torch.isfinite(last["td_loss"]):
                    raise TrainingDiverged(global_step, float(last["td_loss"]))
                memory.update_priorities(batch.indices, last["td_errors"].cpu().numpy())
        # --- sync the target network theta^- every C steps ---------------------------------
        if global_step >= next_sync:
            next_sync += a.target_update_interval
            agent.sync_target()

        # --- log, evaluate, checkpoint -----------------------------------------------------
        if agent.updates >= next_log:  # every 100 updates
            next_log += 100
            run.log_learner(last, agent, global_step, batch.obs)
        sps = (global_step - start_step) / max(time.perf_counter() - start_time, 1e-9)
        run.tick(global_step, epsilon=epsilon, sps=sps)
        result = run.maybe_evaluate(agent, global_step, memory)
        if curriculum is not None and result is not None and curriculum.promote(result, global_step):
            memory.end_episodes(obs)  # the level changes under the agent: a truncation
            envs.close()
            run.env_factory = builders.env_factory(curriculum.config())
            envs = builders.vector_env(run.env_factory, n_envs)
            obs, _ = envs.reset(seed=cfg.seed + global_step)
        if curriculum is not None and result is not None:
            run.eval_tags["level"] = curriculum.level  # the next evaluations' level
            run.logger.scalar("charts/curriculum_level", curriculum.level, global_step)
    envs.close()
    return run.finish(agent, global_step, memory)
