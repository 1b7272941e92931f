"""Both cores used: DQN with acting and learning in two processes (Ape-X style, Horgan et al. 2018).

``loop.py`` does collect -> store -> learn -> sync in turn, so one core waits while the other
works.  Here the **actor** (this process) steps the envs, acts epsilon-greedily and stores
transitions, and owns everything of the run context (logging, evaluation, checkpoints); the
**learner** (a spawned process, ``learner.py``) runs loop.py's learn and sync sections.  The replay memory's
arrays are in shared memory (``shared_replay.py``): what the actor stores, the learner samples,
never copied between them.  ``agent.actor_learner=true`` turns it on; ``auto`` (the main job's
agent, conf/agent/dqn_pixels.yaml) turns it on where it was measured to win: a single pixel run on
two or more free CPU cores (``shared_replay.split_decision``).

The schedule is loop.py's, *in env steps*: the update due at env step g (every ``train_freq``
steps after ``learning_starts``) and the target sync due at g (every ``target_update_interval``)
run once the actor has stored step g.  The actor may run at most ``actor_lead`` train_freq
periods ahead of the learner, so the replay ratio (updates per env step) stays loop.py's.
What differs is Ape-X's price, **staleness**: the actor acts with the learner's theta as copied
every ``weight_sync_updates`` updates, so its policy lags the learner's by up to that many
updates plus the updates still due within the lead (loop.py's actor is never behind), and an
update may sample up to ``actor_lead`` periods of newer transitions than loop.py's would.
Ape-X's actors were ~400 frames stale; small values here keep the learning curve in env
steps loop.py's (measured: docs/benchmark.md).  Timing decides the staleness, so two runs of
the same seed are not bit-identical (loop.py's are).

At an evaluation, a checkpoint or a stop the actor waits until the learner has made every update
due so far and loads the learner's whole state (theta, theta^-, optimiser) into its own agent,
which the run context evaluates and saves as in loop.py.  Shutdown: an exception in either
process stops the other and reaches the user with the learner's traceback; SIGTERM/SIGINT stop
the actor as in loop.py (the learner ignores them and is stopped by the actor); the learner also
stops when the actor's process is gone; the shared segments are unlinked at the end.
"""

from __future__ import annotations

import logging
import pickle
import time
from types import SimpleNamespace
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf

from orbcatch.config.build import vector_env
from orbcatch.dqn.build import dqn_agent, replay_memory
from orbcatch.dqn.learner import (
    ACTOR_STEP,
    NEXT_UPDATE,
    POLL_S,
    STOP,
    RemoteTraceback,
    at_step,
    learner_main,
    threads,
)
from orbcatch.dqn.shared_replay import CONTEXT, SharedArrays, SharedReplayMemory, SharedWeights
from orbcatch.experiment.context import RunContext, TrainingDiverged
from orbcatch.plugins import linear_schedule
from orbcatch.plugins.checks import check_plugins
from orbcatch.plugins.exploration import build_exploration

log = logging.getLogger("orbcatch")
if CONTEXT.get_start_method() == "forkserver":  # the server imports torch, orbcatch and train.py once
    CONTEXT.set_forkserver_preload(["__main__", __name__])

__all__ = ["LearnerProcess", "RemoteTraceback", "train_actor_learner"]


# --- the actor's handle on the learner ---------------------------------------------------
class LearnerProcess:
    """Starts the learner, lets the actor run while it is at most ``actor_lead`` periods ahead,
    relays the learner's reports to the run context, fetches its state, and stops it."""

    def __init__(self, ctx: RunContext, agent: Any, memory: SharedReplayMemory, obs_shape: tuple[int, ...],
                 n_actions: int, cadence: dict[str, int], start_step: int) -> None:
        a, spawn = ctx.cfg.agent, CONTEXT
        self.ctx, self.memory, self.lead = ctx, memory, a.actor_lead * a.train_freq
        self.weights = SharedWeights(agent.q_network)
        self.block = SharedArrays({"control": ((3,), "<i8")})
        self.control = self.block.arrays["control"]
        self.control[:] = (start_step, at_step(cadence["next_update"], start_step, ctx.cfg.num_envs), 0)
        self.conn, child = spawn.Pipe()
        self.state: dict[str, Any] | None = None
        self.process = spawn.Process(target=learner_main, name="orbcatch-learner", daemon=True, args=(
            OmegaConf.to_container(ctx.cfg, resolve=True), tuple(obs_shape), n_actions, str(ctx.device),
            agent.state_dict(), memory, self.weights, self.block, child, cadence, start_step))
        try:
            self.process.start()
        except BaseException:
            self.weights.unlink()
            self.block.unlink()
            raise
        finally:
            child.close()
        log.info("actor/learner split: learner process %d; replay memory in shared memory %s",
                 self.process.pid, memory.block.name)

    def __enter__(self) -> LearnerProcess:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    # --- while the actor runs -----------------------------------------------------------
    def wait_turn(self, step: int) -> None:
        """Block while the actor is ``actor_lead`` train_freq periods ahead of the learner's next update."""
        while step >= self.control[NEXT_UPDATE] + self.lead:
            self.poll(POLL_S)

    def stored(self, step: int) -> None:
        """The actor has stored every transition up to ``step``: the learner may learn on them."""
        self.control[ACTOR_STEP] = step
        self.poll(0.0)

    def poll(self, timeout: float) -> None:
        """Handle the learner's next message, if one comes within ``timeout`` seconds.  The pipe's
        end-of-file is the learner's death (its exit code comes through the fork server, which a
        job scheduler's SIGTERM to the whole job may already have ended)."""
        if self.conn.poll(timeout):
            try:
                message = self.conn.recv()
            except EOFError:
                raise RuntimeError(f"the learner process {self.process.pid} ended without a word (killed? out of "
                                   "memory?); the last good checkpoint is in checkpoints/") from None
            self.dispatch(message)

    def dispatch(self, message: tuple[str, Any]) -> None:
        kind, body = message
        if kind == "state":
            self.state = body
        elif kind == "report":
            step, report = body
            self.ctx.log_learner(report.out, report, step, report.obs)
        elif kind == "diverged":
            raise TrainingDiverged(*body)
        elif kind == "error":
            payload, summary, text = body
            err = pickle.loads(payload) if payload is not None else RuntimeError(summary)
            err.add_note(f"(raised in the learner process {self.process.pid}: its traceback is the one above)")
            raise err from RemoteTraceback(text)
        else:
            raise RuntimeError(f"unexpected message from the learner: {kind!r}")

    def mirror(self, agent: Any) -> dict[str, int]:
        """Load the learner's state, once it has made every update due so far, into ``agent``
        (its epsilon-greedy generator stays the actor's); returns loop.py's cadence counters."""
        self.conn.send(("state",))
        self.state = None
        while self.state is None:
            self.poll(POLL_S)
        body, self.state = self.state, None
        acting = agent.rng.bit_generator.state
        agent.load_state_dict(body["agent"])
        agent.rng.bit_generator.state = acting
        self.memory.rng.bit_generator.state = body["memory_rng"]  # the sampling stream, for last.pt
        return body["loop"]

    def stop(self) -> None:
        """Stop the learner (10 s to finish its chunk of updates, then SIGTERM, then SIGKILL) and
        unlink the shared segments; never raises over the error that brought us here."""
        self.control[STOP] = 1
        try:
            self.conn.send(("stop",))
        except OSError:
            pass
        deadline = time.monotonic() + 10
        while self.process.is_alive() and time.monotonic() < deadline:
            try:
                if self.conn.poll(0.05):
                    self.conn.recv()  # a learner blocked sending a report gets unblocked
            except (EOFError, OSError, pickle.UnpicklingError):
                self.process.join(0.05)
        for end in (self.process.terminate, self.process.kill):
            if self.process.is_alive():
                end()
                self.process.join(5)
        self.process.join()
        self.conn.close()
        self.weights.unlink()
        self.block.unlink()


# --- the actor: loop.py's collect, store and log sections ------------------------------
def due(ctx: RunContext, step: int) -> bool:
    """An evaluation, a checkpoint or a stop comes at this step: the actor needs the learner's state."""
    return step >= ctx.eval_due.next or step >= ctx.checkpoint_due.next or ctx.stop.requested


def train_actor_learner(ctx: RunContext) -> dict[str, Any]:
    cfg = ctx.cfg
    a, n_envs, total_steps = SimpleNamespace(**OmegaConf.to_container(cfg.agent, resolve=True)), cfg.num_envs, cfg.total_steps
    torch.set_num_threads(threads(cfg))
    envs, env_version = vector_env(ctx.env_factory, n_envs), ctx.env_version
    obs_space, n_actions = envs.single_observation_space, int(envs.single_action_space.n)
    agent = dqn_agent(cfg, obs_space.shape, n_actions, ctx.device)  # acts; mirrors the learner when saved
    explore = build_exploration(cfg)
    check_plugins(cfg, ctx.env_factory, agent.q_network, explore, n_actions)
    memory = SharedReplayMemory.share(replay_memory(cfg, obs_space, n_envs))
    try:
        ctx.log_start(agent.q_network, memory)
        global_step = ctx.restore(agent, memory)
        obs = ctx.restore_envs(envs, envs.reset(seed=cfg.seed + global_step)[0])
        exploration_steps = int(a.exploration_fraction * total_steps)
        cadence = ctx.loop_state({"next_update": max(a.learning_starts, global_step) + a.train_freq,
                                  "next_sync": global_step + a.target_update_interval})
        start_step, start_time = global_step, time.perf_counter()
        with LearnerProcess(ctx, agent, memory, obs_space.shape, n_actions, cadence, global_step) as learner:
            while not ctx.training_done(global_step):
                learner.wait_turn(global_step)
                learner.weights.pull(agent.q_network)  # theta as the learner last published it
                # --- collect and store, as loop.py ---------------------------------------
                epsilon = linear_schedule(a.initial_epsilon, a.final_epsilon, exploration_steps, global_step)
                if explore is None:
                    actions = agent.act(obs, epsilon)
                else:
                    actions = np.asarray(explore(agent.q_values(obs), global_step, agent.rng))
                    epsilon = getattr(explore, "epsilon", epsilon)
                next_obs, rewards, terminated, truncated, infos = envs.step(actions)
                real_next = next_obs
                if "_final_obs" in infos:
                    real_next = next_obs.copy()
                    for i in np.flatnonzero(infos["_final_obs"]):
                        real_next[i] = infos["final_obs"][i]
                    ctx.log_episodes(infos["final_info"], infos["_final_info"], global_step + n_envs)
                memory.add(obs, actions, rewards, real_next, terminated, truncated)
                obs = next_obs
                global_step += n_envs
                learner.stored(global_step)  # the learner's learn and sync sections run up to here
                # --- log, evaluate, checkpoint (with the learner's state) ------------------
                sps = (global_step - start_step) / max(time.perf_counter() - start_time, 1e-9)
                ctx.tick(global_step, epsilon=epsilon, sps=sps)
                if due(ctx, global_step):
                    cadence = learner.mirror(agent)
                ctx.maybe_evaluate(agent, global_step, memory, envs, obs, **cadence)
                if ctx.env_version != env_version:  # the curriculum's next level
                    memory.end_episodes(obs)
                    envs.close()
                    envs, env_version = vector_env(ctx.env_factory, n_envs), ctx.env_version
                    obs, _ = envs.reset(seed=cfg.seed + global_step)
            cadence = learner.mirror(agent)
        envs.close()
        return ctx.finish(agent, global_step, memory, loop=cadence)
    finally:
        memory.unlink()
