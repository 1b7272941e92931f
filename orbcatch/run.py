"""A training run's directory and bookkeeping, shared by every agent of the project.

``<run dir>/`` holds ``.hydra/`` (the resolved config), ``tb/`` (TensorBoard events),
``checkpoints/last.pt`` and ``best.pt``, ``eval.gif`` and ``eval.json``.  ``eval.json``
is written last, atomically, and only by a run that finished: a failed run leaves no result.
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
from collections import deque
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch import builders
from orbcatch.allocator import keep_heap
from orbcatch.checkpoint import save_checkpoint
from orbcatch.debug_tools import DebugLogger, QValueRecorder, action_names
from orbcatch.evaluation import evaluate
from orbcatch.logger import RunLogger
from orbcatch.seeding import resolve_device, rng_states, set_rng_states
from orbcatch.video import write_video

log = logging.getLogger("orbcatch")


class TrainingDiverged(RuntimeError):
    def __init__(self, step: int, loss: float) -> None:
        super().__init__(f"the TD loss became {loss} at step {step}: training stopped, the last good "
                         "checkpoint (if any) is kept in checkpoints/; try a lower agent.lr or agent.max_grad_norm")


def write_json(data: dict[str, Any], path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data, indent=2))
    os.replace(tmp, path)


class Run:
    def __init__(self, cfg: DictConfig, run_dir: Path, resume_state: dict[str, Any] | None = None) -> None:
        self.cfg, self.dir, self.resume_state = cfg, Path(run_dir), resume_state
        self.dir.mkdir(parents=True, exist_ok=True)
        self.device = resolve_device(cfg.device)
        if cfg.get("torch_threads"):
            torch.set_num_threads(int(cfg.torch_threads))
        if cfg.get("keep_heap", True):
            keep_heap()  # glibc: freed memory stays for the next update (orbcatch/allocator.py)
        self.env_factory = builders.env_factory(cfg)
        step0 = resume_state["global_step"] if resume_state else 0
        self.logger = RunLogger(self.dir, cfg.total_steps, cfg.progress, purge_step=step0 or None)
        self.history: list[dict[str, Any]] = list(resume_state.get("history", [])) if resume_state else []
        self.best = resume_state.get("best", -math.inf) if resume_state else -math.inf
        self.recent_scores: deque[float] = deque(maxlen=20)
        self.episodes = resume_state.get("episodes", 0) if resume_state else 0
        every_eval, every_ckpt = cfg.eval.every_steps, cfg.checkpoint.every_steps
        self.next_eval = (step0 // every_eval + 1) * every_eval if every_eval else math.inf
        self.next_ckpt = (step0 // every_ckpt + 1) * every_ckpt if every_ckpt else math.inf
        self.start_time, self.wall_before = time.perf_counter(), resume_state.get("wall_seconds", 0.0) if resume_state else 0.0
        self.last_tick, self.sps = 0.0, 0.0
        self.debug: DebugLogger | None = None
        self.eval_tags: dict[str, Any] = {}  # added to every history entry, e.g. the curriculum level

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
        self.logger.hyperparameters(config, {"eval/return_mean": 0.0, "eval/catch_rate": 0.0})

    def restore(self, agent: Any, memory: Any | None = None) -> int:
        """Load the resumed state into the agent (and memory); returns the global step."""
        state = self.resume_state
        if not state:
            return 0
        agent.load_state_dict(state["agent"])
        set_rng_states(state["rng_states"])
        if memory is not None and state.get("memory") is not None:
            memory.load_state_dict(state["memory"])
        log.info("resumed from %s at step %d", state["path"], state["global_step"])
        return int(state["global_step"])

    # --- logging ------------------------------------------------------------------------
    def log_episodes(self, final_info: dict[str, Any], mask: np.ndarray, step: int) -> None:
        for i in np.flatnonzero(mask):
            episode = final_info["episode"]
            score = float(final_info["game_score"][i]) if "game_score" in final_info else float(episode["r"][i])
            self.recent_scores.append(score)
            self.episodes += 1
            self.logger.scalars({"charts/episodic_game_score": score,
                                 "charts/episodic_return": float(episode["r"][i]),
                                 "charts/episodic_length": float(episode["l"][i])}, step)
            if "catches" in final_info:
                caught, missed = int(final_info["catches"][i]), int(final_info["misses"][i])
                self.logger.scalar("charts/catch_rate", caught / max(caught + missed, 1), step)

    def log_learner(self, out: dict[str, Any], agent: Any, step: int, obs: np.ndarray | None = None) -> None:
        """Scalars, and (orbcatch.debug_tools) histograms and the frame stack of the replay sample ``obs``."""
        self.logger.scalars({"losses/td_loss": out["td_loss"], "losses/q_values": out["q_values"],
                             "losses/grad_norm": out["grad_norm"], "losses/target_lag": agent.target_lag()}, step)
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
        score = float(np.mean(self.recent_scores)) if self.recent_scores else float("nan")
        self.logger.progress(step, sps=sps, score=score, eps=epsilon)

    # --- evaluation and checkpoints -----------------------------------------------------
    def maybe_evaluate(self, agent: Any, step: int, memory: Any | None = None) -> dict[str, Any] | None:
        """Evaluate and checkpoint when due; returns the evaluation's result, if one ran."""
        result = None
        if step >= self.next_eval:
            self.next_eval += self.cfg.eval.every_steps
            if step < self.cfg.total_steps:  # the final evaluation is finish()'s
                result = self.evaluate(agent, step)
        if step >= self.next_ckpt:
            self.next_ckpt += self.cfg.checkpoint.every_steps
            self.save(agent, step, memory, "last.pt")
        return result

    def evaluate(self, agent: Any, step: int, video: bool = False) -> dict[str, Any]:
        e = self.cfg.eval
        recorder = QValueRecorder(agent) if video and hasattr(agent, "q_values") else None
        rng = np.random.default_rng(e.seed)  # its own draws: evaluating never shifts training's
        result = evaluate(lambda obs: agent.act(obs, e.epsilon, rng), self.env_factory, e.episodes, e.seed, video,
                          recorder)
        if recorder is not None:  # Q(s, a) of each action beside each frame of the video
            names = action_names(self.cfg.env.get("family"), len(recorder.q_values[0]))
            result["frames"] = recorder.annotate(result["frames"], names)
        wall = self.wall_seconds()
        figures = {"eval/return_mean": result["return_mean"], "eval/return_std": result["return_std"]}
        if "catch_rate" in result:
            figures["eval/catch_rate"] = result["catch_rate"]
        self.logger.scalars(figures, step)
        self.history.append({"step": step, "wall_seconds": wall, "return_mean": result["return_mean"],
                             "return_std": result["return_std"], "catch_rate": result.get("catch_rate"),
                             **self.eval_tags})
        log.info("eval @ %d: game score %.2f +- %.2f%s", step, result["return_mean"], result["return_std"],
                 f", catch rate {result['catch_rate']:.1%}" if "catch_rate" in result else "")
        if result["return_mean"] > self.best:
            self.best = result["return_mean"]
            self.save(agent, step, None, "best.pt")
        return result

    def wall_seconds(self) -> float:
        return self.wall_before + time.perf_counter() - self.start_time

    def save(self, agent: Any, step: int, memory: Any | None, name: str) -> Path:
        state = {"agent": agent.state_dict(), "agent_name": self.cfg.agent.name, "global_step": step,
                 "config": OmegaConf.to_container(self.cfg, resolve=True), "rng_states": rng_states(),
                 "history": self.history, "best": self.best, "episodes": self.episodes,
                 "wall_seconds": self.wall_seconds(),
                 "memory": memory.state_dict() if memory is not None and self.cfg.checkpoint.save_replay else None}
        return save_checkpoint(state, self.dir / "checkpoints" / name)

    def steps_to_threshold(self) -> int | None:
        threshold = self.cfg.env.get("threshold")
        key = "catch_rate" if self.cfg.env.get("family") == "orbcatch" else "return_mean"
        for entry in self.history:
            if threshold is not None and entry.get(key) is not None and entry[key] >= threshold:
                return int(entry["step"])
        return None

    def finish(self, agent: Any, step: int, memory: Any | None = None, extra: dict[str, Any] | None = None) -> dict[str, Any]:
        """Final evaluation (with video), last checkpoint, then eval.json: the run's result."""
        result = self.evaluate(agent, step, video=bool(self.cfg.eval.video))
        frames = result.pop("frames", None)
        if frames:
            fps = 20
            write_video(frames[:400], self.dir / "eval.gif", fps=fps)
            self.logger.video("eval/video", frames[:400], step, fps=fps)
        self.save(agent, step, memory, "last.pt")
        wall = self.wall_seconds()
        result.update({"agent": self.cfg.agent.name, "env": self.cfg.env.id, "seed": self.cfg.seed,
                       "env_steps": int(step), "wall_seconds": wall, "sps": step / max(wall, 1e-9),
                       "episodes_trained": self.episodes, "steps_to_threshold": self.steps_to_threshold(),
                       "history": self.history, **(extra or {})})
        if "catch_rate" not in result:
            result["catch_rate"] = None
        self.logger.close()
        write_json(result, self.dir / "eval.json")
        return result
