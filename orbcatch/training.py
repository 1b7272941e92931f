"""``train(cfg)``: the typed, testable entry point behind ``train.py`` (lightning-hydra style).

It checks the config, picks the run directory (Hydra's, or the resumed run's), dispatches
on ``cfg.agent.family`` and returns the final evaluation score, so that the Optuna sweeper
can optimise it.
"""

from __future__ import annotations

import json
import logging
from datetime import datetime
from pathlib import Path

from omegaconf import DictConfig, OmegaConf, open_dict

from orbcatch.checkpoint import CheckpointError, load_checkpoint
from orbcatch.config_checks import ConfigError, check_common, check_dqn
from orbcatch.run import Run, TrainingDiverged
from orbcatch.seeding import resolve_device, seed_everything

log = logging.getLogger("orbcatch")

FAMILIES = ("online", "tabular", "nfq", "sb3")
# errors a user can cause and fix: train.py prints their one line and exits non-zero
USER_ERRORS = (ConfigError, CheckpointError, MemoryError, ValueError, TypeError, ImportError)


def current_run_dir(cfg: DictConfig) -> Path:
    if cfg.get("run_dir"):
        return Path(cfg.run_dir)
    from hydra.core.hydra_config import HydraConfig

    if HydraConfig.initialized():
        return Path(HydraConfig.get().runtime.output_dir)
    return Path("outputs") / "manual" / datetime.now().strftime("%Y-%m-%d_%H-%M-%S")


def in_multirun() -> bool:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def finished_result(run_dir: Path) -> dict | None:
    """The eval.json of a run directory that already finished (a resumed sweep skips it)."""
    path = run_dir / "eval.json"
    return json.loads(path.read_text()) if path.is_file() else None


def _command_line_keys() -> set[str]:
    from hydra.core.hydra_config import HydraConfig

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
    family = cfg.agent.get("family")
    if family not in FAMILIES:
        raise ConfigError(f"agent.family = {family!r} is unknown; allowed: {list(FAMILIES)}")
    if family == "tabular":
        from orbcatch.tabular.runner import run_tabular

        return float(run_tabular(cfg, current_run_dir(cfg))["return_mean"])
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
    resolve_device(cfg.device)
    if family == "online":
        check_dqn(cfg)
    seed_everything(cfg.seed)
    run = Run(cfg, run_dir, state)
    if family == "online":
        from orbcatch.loop import train_dqn

        result = train_dqn(cfg, run)
    elif family == "nfq":
        from orbcatch.agents.nfq import train_nfq

        result = train_nfq(cfg, run)
    else:
        from orbcatch.agents.sb3_dqn import train_sb3_dqn

        result = train_sb3_dqn(cfg, run)
    return float(result["return_mean"])


__all__ = ["USER_ERRORS", "TrainingDiverged", "train"]
