"""The online training loop of DQN, top to bottom: collect -> store -> learn -> sync -> log.

The loop owns the envs, the agent and the replay memory; everything else (the env factory,
logging, evaluation, checkpoints, the run's result) is the run context's
(``orbcatch/experiment/context.py``), the same for every agent of the project.
"""

from __future__ import annotations

import logging
import time
from types import SimpleNamespace
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf

from orbcatch.config.build import vector_env
from orbcatch.dqn.actor_learner import train_actor_learner
from orbcatch.dqn.aux_state import state_targets
from orbcatch.dqn.build import dqn_agent, replay_memory
from orbcatch.dqn.shared_replay import split_decision
from orbcatch.experiment.context import RunContext, TrainingDiverged
from orbcatch.plugins import linear_schedule
from orbcatch.plugins.checks import check_plugins
from orbcatch.plugins.exploration import build_exploration

log = logging.getLogger("orbcatch")


def train_dqn(ctx: RunContext) -> dict[str, Any]:
    cfg = ctx.cfg
    split, why = split_decision(cfg, str(ctx.device))
    if cfg.agent.get("actor_learner") == "auto":
        log.info(why)
    if split:  # acting and learning in two processes (Ape-X style)
        return train_actor_learner(ctx)
    # plain attributes: DictConfig lookups are slow in a loop that runs every env step
    a, n_envs, total_steps = SimpleNamespace(**OmegaConf.to_container(cfg.agent, resolve=True)), cfg.num_envs, cfg.total_steps
    envs, env_version = vector_env(ctx.env_factory, n_envs), ctx.env_version
    obs_space, n_actions = envs.single_observation_space, int(envs.single_action_space.n)
    agent = dqn_agent(cfg, obs_space.shape, n_actions, ctx.device)
    explore = build_exploration(cfg)  # None: the agent's own epsilon-greedy
    check_plugins(cfg, ctx.env_factory, agent.q_network, explore, n_actions)
    memory = replay_memory(cfg, obs_space, n_envs)
    aux_dim = memory.aux_dim  # > 0: the auxiliary state loss's x(s) is stored with each obs (dqn/aux_state.py)
    ctx.log_start(agent.q_network, memory)
    global_step = ctx.restore(agent, memory)
    obs = ctx.restore_envs(envs, envs.reset(seed=cfg.seed + global_step)[0])  # mid-episode, where saved
    aux = state_targets(envs) if aux_dim else None  # x(s) of obs, stored with it (dqn/aux_state.py)
    exploration_steps = int(a.exploration_fraction * total_steps)
    cadence = ctx.loop_state({"next_update": max(a.learning_starts, global_step) + a.train_freq,
                              "next_sync": global_step + a.target_update_interval})  # as saved, when exact
    next_update, next_sync = cadence["next_update"], cadence["next_sync"]
    start_step, start_time, last, next_log = global_step, time.perf_counter(), {}, agent.updates + 100

    while not ctx.training_done(global_step):  # total_steps (or eval.stop_at_threshold)
        # --- collect: epsilon-greedy on the online network (or the exploration plug-in) ---
        epsilon = linear_schedule(a.initial_epsilon, a.final_epsilon, exploration_steps, global_step)
        if explore is None:
            actions = agent.act(obs, epsilon)
        else:  # a plug-in policy (orbcatch.plugins.ExplorationPolicy)
            actions = np.asarray(explore(agent.q_values(obs), global_step, agent.rng))
            epsilon = getattr(explore, "epsilon", epsilon)
        next_obs, rewards, terminated, truncated, infos = envs.step(actions)
        # --- store: the *final* observation of an ended episode, not the reset one ---------
        real_next = next_obs
        if "_final_obs" in infos:
            real_next = next_obs.copy()
            for i in np.flatnonzero(infos["_final_obs"]):
                real_next[i] = infos["final_obs"][i]
            ctx.log_episodes(infos["final_info"], infos["_final_info"], global_step + n_envs)
        memory.add(obs, actions, rewards, real_next, terminated, truncated, aux)
        obs = next_obs
        aux = state_targets(envs) if aux_dim else None  # x(s) of the new obs (a reset one after an end)
        global_step += n_envs

        # --- learn: gradient_steps updates on minibatches from D, every train_freq env steps
        if global_step >= next_update:
            next_update += a.train_freq
            beta = linear_schedule(a.per_beta0, 1.0, total_steps, global_step)  # PER's annealing
            last, batch = agent.learn(memory, a.gradient_steps, a.batch_size, beta)
            if not torch.isfinite(last["td_loss"]):
                raise TrainingDiverged(global_step, float(last["td_loss"]))
        # --- sync the target network theta^- every C steps ---------------------------------
        if global_step >= next_sync:
            next_sync += a.target_update_interval
            agent.sync_target()

        # --- log, evaluate, checkpoint -----------------------------------------------------
        if agent.updates >= next_log:  # every 100 updates
            next_log += 100
            ctx.log_learner(last, agent, global_step, batch.obs)
        sps = (global_step - start_step) / max(time.perf_counter() - start_time, 1e-9)
        ctx.tick(global_step, epsilon=epsilon, sps=sps)
        ctx.maybe_evaluate(agent, global_step, memory, envs, obs, next_update=next_update, next_sync=next_sync)
        if ctx.env_version != env_version:  # a hook changed the env (the curriculum's next level)
            memory.end_episodes(obs)  # the level changes under the agent: a truncation
            envs.close()
            envs, env_version = vector_env(ctx.env_factory, n_envs), ctx.env_version
            obs, _ = envs.reset(seed=cfg.seed + global_step)
            aux = state_targets(envs) if aux_dim else None
    envs.close()
    return ctx.finish(agent, global_step, memory, loop={"next_update": next_update, "next_sync": next_sync})
