"""The run context: what every agent's loop is given, built once before the agent.

``<run dir>/`` holds ``.hydra/`` (the resolved config), ``tb/`` (TensorBoard events),
``checkpoints/last.pt`` and ``best.pt``, ``eval.gif`` (and ``eval_<step>.gif`` of every
``eval.video_every``-th periodic evaluation) and ``eval.json``.  ``eval.json``
is written last, atomically, and only by a run that finished: a failed run leaves no result.
Nothing is written before the loop's ``log_start`` (a run refused by a check leaves no files).

Checkpoints carry a ``phase``: ``training`` (periodic), ``trained`` (written just before the
final evaluation: a run killed during it resumes straight into the evaluation) and
``evaluated``.  They also carry the loop's own state (``loop``: the DQN update cadence, say)
and, where the env's state is plain data (``experiment/envstate.py``), the envs mid-episode,
so that a resume with the replay memory saved continues the very same run.

A loop uses the context for everything that is not learning: the env factory, logging,
evaluation on the shared protocol, checkpoints, and ``finish``.  Hooks (the curriculum, a
benchmark's timer) see every evaluation through ``after_evaluation``; they never patch the
context.
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from orbcatch.config.build import env_factory
from orbcatch.errors import OrbCatchError, RunStopped
from orbcatch.experiment.checkpoint import save_checkpoint, write_failure
from orbcatch.experiment.debug import CARD_SIZE, DebugLogger, QValueRecorder, action_names
from orbcatch.experiment.envstate import restore as restore_env_state
from orbcatch.experiment.envstate import snapshot
from orbcatch.experiment.evaluation import evaluate
from orbcatch.experiment.logger import RunLogger, hparams_of
from orbcatch.experiment.record import Every, RunRecord
from orbcatch.experiment.seeding import rng_states, set_rng_states
from orbcatch.experiment.stop import StopFlag
from orbcatch.experiment.video import encode_gif, write_bytes

log = logging.getLogger("orbcatch")


class TrainingDiverged(OrbCatchError, RuntimeError):
    def __init__(self, step: int, loss: float) -> None:
        super().__init__(f"the TD loss became {loss} at step {step}: training stopped, the last good "
                         "checkpoint (if any) is kept in checkpoints/; try a lower agent.lr or agent.max_grad_norm")


class Hook(Protocol):
    """Sees the run: ``start`` once (after a resume), ``after_evaluation`` after each evaluation."""

    def start(self, ctx: RunContext) -> None: ...
    def after_evaluation(self, ctx: RunContext, result: dict[str, Any], step: int) -> None: ...


def write_json(data: dict[str, Any], path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        tmp.write_text(json.dumps(data, indent=2))
        os.replace(tmp, path)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        raise write_failure(err, path, path.parent / "checkpoints" / "last.pt") from err


class RunContext:
    def __init__(self, cfg: DictConfig, run_dir: Path, device: torch.device,
                 resume_state: dict[str, Any] | None = None, hooks: list[Hook] | None = None,
                 stop: StopFlag | None = None) -> None:
        self.cfg, self.dir, self.device, self.resume_state = cfg, Path(run_dir), device, resume_state
        self.stop = stop or StopFlag()  # training.train's signal handlers set it
        self.keep_memory = False  # True: the memory is always saved (NFQ's D is all the method has)
        self.exact = False  # a resume restored the memory too: the loop's saved cadence applies
        self.env_factory: Callable[..., gym.Env] = env_factory(cfg)
        self.env_version = 0  # bumped when a hook changes the env (the curriculum's next level)
        self.step0 = resume_state["global_step"] if resume_state else 0
        self._logger: RunLogger | None = None
        self.record = RunRecord(resume_state)
        self.eval_due = Every(cfg.eval.every_steps, self.step0)
        video_every = int(cfg.eval.get("video_every", 0)) if cfg.eval.video else 0
        self.video_due = Every(cfg.eval.every_steps * video_every, self.step0)  # a GIF every N-th evaluation
        self.checkpoint_due = Every(cfg.checkpoint.every_steps, self.step0)
        self.eval_tags: dict[str, Any] = {}  # added to every history entry, e.g. the curriculum level
        self.hooks = list(hooks or [])
        self.last_tick, self.sps, self.debug = 0.0, 0.0, None
        self.reached_threshold = False  # eval.stop_at_threshold: an evaluation reached env.threshold
        self.total_steps = int(cfg.total_steps)  # read every env step (training_done): no DictConfig lookup
        for hook in self.hooks:
            hook.start(self)

    @property
    def logger(self) -> RunLogger:
        """TensorBoard and the progress bar, created (with the run dir's tb/) at first use."""
        if self._logger is None:
            try:
                self._logger = RunLogger(self.dir, self.cfg.total_steps, self.cfg.progress, purge_step=self.step0 or None)
            except OSError as err:
                raise write_failure(err, self.dir / "tb", self.dir / "checkpoints" / "last.pt") from err
        return self._logger

    def set_env(self, cfg: DictConfig, **tags: Any) -> None:
        """A hook's new env (same spaces): loops rebuild their envs when ``env_version`` changes."""
        self.env_factory, self.env_version = env_factory(cfg), self.env_version + 1
        self.eval_tags.update(tags)

    # --- start / resume -----------------------------------------------------------------
    def log_start(self, network: torch.nn.Module | None, memory: Any | None = None) -> None:
        """``network`` None: an agent without torch parameters (tree-based FQI)."""
        cfg = self.cfg
        log.info("run dir: %s", self.dir)
        log.info("env: %s %s | preprocess: %s | agent: %s | device: %s", cfg.env.id,
                 cfg.env.get("kwargs", {}).get("level", {}).get("name", ""), dict(cfg.get("preprocess", {})),
                 cfg.agent.name, self.device)
        if network is None:
            log.info("model: %s regressor", cfg.agent.get("regressor"))
        else:
            log.info("model: %s (%s parameters)", cfg.model._target_, f"{sum(p.numel() for p in network.parameters()):,}")
        if memory is not None:
            log.info("replay memory: %s transitions x %.0f bytes = %.2f GiB", f"{cfg.agent.buffer_size:,}",
                     memory.bytes_per_transition, memory.nbytes_planned / 2**30)
        config = OmegaConf.to_container(cfg, resolve=True)
        overrides, choices = [], {}
        if HydraConfig.initialized():  # the command line's overrides: in a sweep, the swept keys
            overrides, choices = list(HydraConfig.get().overrides.task), dict(HydraConfig.get().runtime.choices)
        self.logger.hyperparameters(config, {"eval/return_mean": 0.0, "eval/catch_rate": 0.0},
                                    hparams_of(config, overrides, choices))

    def restore(self, agent: Any, memory: Any | None = None) -> int:
        """Load the resumed state into the agent (and memory); returns the global step."""
        state = self.resume_state
        if not state:
            return 0
        agent.load_state_dict(state["agent"])
        set_rng_states(state["rng_states"])
        if memory is not None and state.get("memory") is not None:
            memory.load_state_dict(state["memory"])
            self.exact = True
        self.exact = self.exact or memory is None
        log.info("resumed from %s at step %d%s", state["path"], state["global_step"],
                 "" if self.exact else " (no replay memory saved: it starts empty; checkpoint.save_replay=true "
                 "for an exact resume)")
        return int(state["global_step"])

    def restore_envs(self, envs: Any, obs: Any) -> Any:
        """A resumed run's envs as they were (mid-episode), where their state was saved; else
        ``obs`` (new episodes).  Returns the observation to act on."""
        snap = (self.resume_state or {}).get("envs")
        if snap is None:
            if self.resume_state:
                log.info("the env's state was not saved (not plain data): the resumed run starts new episodes")
            return obs
        saved = restore_env_state(envs, snap)
        return obs if saved is None else saved

    def loop_state(self, defaults: dict[str, Any]) -> dict[str, Any]:
        """The loop's own counters as the checkpoint saved them (after an exact resume), else ``defaults``."""
        saved = (self.resume_state or {}).get("loop") or {}
        return {**defaults, **saved} if self.exact else dict(defaults)

    # --- logging ------------------------------------------------------------------------
    def log_episodes(self, final_info: dict[str, Any], mask: np.ndarray, step: int) -> None:
        for i in np.flatnonzero(mask):
            episode = final_info["episode"]
            score = float(final_info["game_score"][i]) if "game_score" in final_info else float(episode["r"][i])
            self.record.add_episode(score)
            self.logger.scalars({"charts/episodic_game_score": score,
                                 "charts/episodic_return": float(episode["r"][i]),
                                 "charts/episodic_length": float(episode["l"][i])}, step)
            if "catches" in final_info:
                caught, missed = int(final_info["catches"][i]), int(final_info["misses"][i])
                self.logger.scalar("charts/catch_rate", caught / max(caught + missed, 1), step)

    def log_learner(self, out: dict[str, Any], agent: Any, step: int, obs: np.ndarray | None = None) -> None:
        """Scalars, and (experiment/debug.py) histograms and the frame stack of the replay sample ``obs``."""
        self.logger.scalars({"losses/td_loss": out["td_loss"], "losses/q_values": out["q_values"],
                             "losses/grad_norm": out["grad_norm"], "losses/target_lag": agent.target_lag()}, step)
        if "aux_loss" in out:  # the auxiliary state loss (dqn/aux_state.py)
            self.logger.scalar("losses/aux_state_loss", out["aux_loss"], step)
        self.logger.scalar("charts/SPS", self.sps, step)
        if self.debug is None:
            self.debug = DebugLogger(self.logger, self.dir, self.cfg.total_steps // 10, self.cfg.total_steps // 50)
        self.debug.log(out, agent, step, obs)

    def tick(self, step: int, epsilon: float, sps: float) -> None:
        now = time.perf_counter()
        if now - self.last_tick < 1.0:
            return
        self.last_tick, self.sps = now, sps
        self.logger.scalar("charts/epsilon", epsilon, step)
        self.logger.progress(step, sps=sps, score=self.record.recent_score(), eps=epsilon)

    # --- evaluation and checkpoints -----------------------------------------------------
    @property
    def score_key(self) -> str:
        """What ``env.threshold`` is compared with: the catch rate on OrbCatch, the mean return elsewhere."""
        return "catch_rate" if self.cfg.env.get("family") == "orbcatch" else "return_mean"

    def training_done(self, step: int) -> bool:
        """The loops' stopping rule: ``total_steps`` reached, or (``eval.stop_at_threshold``) an
        evaluation that reached ``env.threshold`` -- "train until the agent is good"."""
        return step >= self.total_steps or self.reached_threshold

    def maybe_evaluate(self, agent: Any, step: int, memory: Any | None = None, envs: Any | None = None,
                       obs: Any | None = None, **loop: Any) -> dict[str, Any] | None:
        """Evaluate and checkpoint when due, and stop (``last.pt``, then ``RunStopped``) when a
        signal asked for it; ``envs``, ``obs`` and the ``loop`` counters go into the checkpoint."""
        result = None
        if self.eval_due.due(step) and step < self.cfg.total_steps:  # the final evaluation is finish()'s
            video = self.video_due.due(step)
            result = self.evaluate(agent, step, video=video, gif=f"eval_{step}.gif" if video else None)
        if self.checkpoint_due.due(step) or self.stop.requested:
            path = self.save(agent, step, memory, "last.pt", envs=envs, obs=obs, loop=loop)
            if self.stop.requested:
                self.close()
                raise RunStopped(self.stop.signum, step, str(path))
        return result

    def evaluate(self, agent: Any, step: int, video: bool = False, gif: str | None = None) -> dict[str, Any]:
        """``gif``: the video's file name, written here (its encoding counts as evaluation time, never
        training's); None: the frames are returned in ``result["frames"]``."""
        e, start = self.cfg.eval, time.perf_counter()
        recorder = QValueRecorder(agent) if video and hasattr(agent, "q_values") else None
        rng = np.random.default_rng(e.seed)  # its own draws: evaluating never shifts training's
        result = evaluate(lambda obs: agent.act(obs, e.epsilon, rng), self.env_factory, e.episodes, e.seed, video,
                          recorder)
        if recorder is not None:  # Q(s, a) of each action beside each frame of the video
            names = action_names(self.cfg.env.get("family"), len(recorder.q_values[0]))
            result["frames"] = recorder.annotate(result["frames"], names, card=CARD_SIZE)
        if gif is not None and result.get("frames"):
            self.write_video(result.pop("frames"), step, gif)
        figures = {"eval/return_mean": result["return_mean"], "eval/return_std": result["return_std"]}
        if "catch_rate" in result:
            figures["eval/catch_rate"] = result["catch_rate"]
        self.logger.scalars(figures, step)
        best = self.record.add_evaluation(step, result, time.perf_counter() - start, dict(self.eval_tags))
        log.info("eval @ %d: game score %.2f +- %.2f%s", step, result["return_mean"], result["return_std"],
                 f", catch rate {result['catch_rate']:.1%}" if "catch_rate" in result else "")
        if best:
            self.save(agent, step, None, "best.pt")
        threshold = self.cfg.env.get("threshold")
        if (self.cfg.eval.get("stop_at_threshold") and not self.reached_threshold
                and self.record.steps_to_threshold(threshold, self.score_key) is not None):
            self.reached_threshold = True
            log.info("%s %.3g >= env.threshold %g at step %d: training stops here (eval.stop_at_threshold)",
                     self.score_key, result[self.score_key], threshold, step)
        for hook in self.hooks:
            hook.after_evaluation(self, result, step)
        return result

    def write_video(self, frames: list[np.ndarray], step: int, name: str) -> None:
        """Encoded once: the same bytes in ``<run dir>/<name>`` and in TensorBoard's ``eval/video`` at ``step``."""
        gif = encode_gif(frames[:400], fps=20)
        write_bytes(gif, self.dir / name)
        self.logger.gif("eval/video", gif, *np.asarray(frames[0]).shape[:2], step)

    def save(self, agent: Any, step: int, memory: Any | None, name: str, phase: str = "training",
             envs: Any | None = None, obs: Any | None = None, loop: dict[str, Any] | None = None) -> Path:
        keep = memory is not None and (self.cfg.checkpoint.save_replay or self.keep_memory)
        state = {"agent": agent.state_dict(), "agent_name": self.cfg.agent.name, "global_step": step,
                 "phase": phase, "config": OmegaConf.to_container(self.cfg, resolve=True), "rng_states": rng_states(),
                 **self.record.state_dict(), "memory": memory.state_dict() if keep else None,
                 "loop": dict(loop or {}), "envs": snapshot(envs, obs) if envs is not None else None}
        return save_checkpoint(state, self.dir / "checkpoints" / name)

    def close(self) -> None:
        if self._logger is not None:
            self._logger.close()
            self._logger = None

    def finish(self, agent: Any, step: int, memory: Any | None = None, extra: dict[str, Any] | None = None,
               loop: dict[str, Any] | None = None) -> dict[str, Any]:
        """``last.pt`` marked "trained" (a kill during the final evaluation resumes into it),
        the final evaluation (with video), ``last.pt`` again, then eval.json: the run's result."""
        self.save(agent, step, memory, "last.pt", phase="trained", loop=loop)
        result = self.evaluate(agent, step, video=bool(self.cfg.eval.video))
        r, wall = self.record, self.record.wall_seconds()  # stopped before the GIF: encoding it is no training
        if self.reached_threshold and len(r.history) > 1 and r.history[-2]["step"] == step:
            del r.history[-2]  # stopped at the threshold: the final evaluation replaces that step's periodic one
        frames = result.pop("frames", None)
        if frames:
            self.write_video(frames, step, "eval.gif")
        self.save(agent, step, memory, "last.pt", phase="evaluated", loop=loop)
        result.update({"agent": self.cfg.agent.name, "env": self.cfg.env.id, "seed": self.cfg.seed,
                       "env_steps": int(step), "wall_seconds": wall, "eval_seconds": r.eval_seconds,
                       "train_seconds": wall - r.eval_seconds, "sps": step / max(wall - r.eval_seconds, 1e-9),
                       "episodes_trained": r.episodes,
                       "steps_to_threshold": r.steps_to_threshold(self.cfg.env.get("threshold"), self.score_key),
                       "history": r.history, **(extra or {})})
        result.setdefault("catch_rate", None)
        self.close()
        write_json(result, self.dir / "eval.json")
        return result
