"""``train(cfg)``: the typed, testable entry point behind ``train.py`` (lightning-hydra style).

checks -> run context -> ``registry.lookup(cfg.agent.family).train(ctx)`` -> the final score,
which ``train.py`` returns so that the Optuna sweeper can optimise it.
"""

from __future__ import annotations

import json
import logging
from datetime import datetime
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict

from orbcatch.config.checks import check_common
from orbcatch.errors import ConfigError, OrbCatchError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.experiment.context import RunContext, TrainingDiverged
from orbcatch.experiment.curriculum import Curriculum
from orbcatch.experiment.process import configure_process
from orbcatch.experiment.seeding import resolve_device, seed_everything
from orbcatch.registry import lookup

log = logging.getLogger("orbcatch")

# the errors a user made and can fix: train.py prints their one line (anything else keeps its traceback)
USER_ERRORS = (OrbCatchError,)


def current_run_dir(cfg: DictConfig) -> Path:
    if cfg.get("run_dir"):
        return Path(cfg.run_dir)
    if HydraConfig.initialized():
        return Path(HydraConfig.get().runtime.output_dir)
    return Path("outputs") / "manual" / datetime.now().strftime("%Y-%m-%d_%H-%M-%S")


def in_multirun() -> bool:
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def finished_result(run_dir: Path) -> dict | None:
    """The eval.json of a run directory that already finished (a resumed sweep skips it)."""
    path = run_dir / "eval.json"
    return json.loads(path.read_text()) if path.is_file() else None


def _command_line_keys() -> set[str]:
    if not HydraConfig.initialized():
        return set()
    return {o.split("=", 1)[0].lstrip("+~") for o in HydraConfig.get().overrides.task}


def resume_config(cfg: DictConfig) -> tuple[DictConfig, Path, dict]:
    """The checkpoint's own config (the same run), with total_steps / progress / device from
    the command line, so ``resume=<dir> total_steps=200000`` extends a run."""
    state = load_checkpoint(cfg.resume)
    saved = OmegaConf.create(state["config"])
    given = _command_line_keys() or {"total_steps"}
    with open_dict(saved):
        for key in ("total_steps", "progress", "device", "torch_threads"):
            if key in given or key == "progress":
                saved[key] = cfg[key]
        saved.resume = None
    if state["global_step"] >= saved.total_steps:
        raise ConfigError(f"the checkpoint is at step {state['global_step']} and total_steps = "
                          f"{saved.total_steps}; allowed: total_steps > {state['global_step']} to continue")
    return saved, Path(state["path"]).parent.parent, state


def train(cfg: DictConfig) -> float:
    """Train the configured agent; returns the final evaluation's mean game score (or return)."""
    spec = lookup(cfg.agent.get("family"))
    if spec.run is not None:  # a family with its own run directory (the tabular solvers)
        return float(spec.run(cfg, current_run_dir(cfg))["return_mean"])
    run_dir, state = current_run_dir(cfg), None
    done = finished_result(run_dir) if cfg.get("skip_finished", True) else None
    if done is not None:
        log.info("%s already holds eval.json: skipped (skip_finished=false to train again)", run_dir)
        return float(done["return_mean"])
    if in_multirun() and not cfg.get("torch_threads"):
        with open_dict(cfg):  # parallel jobs: one thread each, no oversubscription
            cfg.torch_threads = 1
    if cfg.get("resume"):
        cfg, run_dir, state = resume_config(cfg)
    check_common(cfg)
    device = resolve_device(cfg.device)
    if spec.check is not None:
        spec.check(cfg)
    hooks = [Curriculum(cfg)] if cfg.get("curriculum") else []
    seed_everything(cfg.seed)
    configure_process(cfg)
    result = spec.train(RunContext(cfg, run_dir, device, state, hooks))
    return float(result["return_mean"])


__all__ = ["USER_ERRORS", "TrainingDiverged", "train"]
