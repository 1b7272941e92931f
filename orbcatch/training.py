"""``train(cfg)``: the typed, testable entry point behind ``train.py`` (lightning-hydra style).

checks (all of them, before any file is written) -> the run dir's lock -> run context ->
``registry.lookup(cfg.agent.family).train(ctx)`` -> the final score, which ``train.py`` returns
so that the Optuna sweeper can optimise it.  SIGTERM/SIGINT during the run: ``last.pt`` at the
next step boundary, then ``RunStopped`` (exit 143/130); ``resume=<run dir>`` goes on.
"""

from __future__ import annotations

import errno
import json
import logging
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf, open_dict

from orbcatch.config.checks import check_common, user_targets
from orbcatch.config.compose import compose_config
from orbcatch.errors import ConfigError, OrbCatchError, RunStopped
from orbcatch.experiment.checkpoint import load_checkpoint, write_failure
from orbcatch.experiment.context import RunContext, TrainingDiverged
from orbcatch.experiment.curriculum import Curriculum
from orbcatch.experiment.process import configure_process
from orbcatch.experiment.rundir import RunDirLock
from orbcatch.experiment.seeding import resolve_device, seed_everything
from orbcatch.experiment.stop import StopFlag, stop_on_signals
from orbcatch.registry import lookup

log = logging.getLogger("orbcatch")

# the errors a user made and can fix: train.py prints their one line (anything else keeps its traceback)
USER_ERRORS = (OrbCatchError,)
# what a resume may change (the run stays the same run); everything else is its identity
RESUME_MAY_CHANGE = ("total_steps", "progress", "device", "torch_threads", "eval", "checkpoint", "resume",
                     "run_dir", "skip_finished", "trusted_targets", "keep_heap", "hydra")
# an OSError with one of these is the machine's refusal (full disk, no permission), not a bug
MACHINE_REFUSALS = (errno.ENOSPC, errno.EDQUOT, errno.EACCES, errno.EPERM, errno.EROFS)
IDENTITY = ("env", "model", "agent", "preprocess", "reward", "exploration", "seed", "num_envs", "curriculum")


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


def _command_line_keys() -> list[str] | None:
    """The keys of the command line's overrides (None outside ``@hydra.main``)."""
    if not HydraConfig.initialized():
        return None
    return [o.split("=", 1)[0].lstrip("+~") for o in HydraConfig.get().overrides.task]


def _plain(node: Any) -> Any:
    return OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node


def _may_change(key: str) -> bool:
    return key.split(".", 1)[0] in RESUME_MAY_CHANGE


def identity_changes(cfg: DictConfig, saved: DictConfig, keys: list[str] | None) -> list[str]:
    """The overrides that would make ``resume=`` a different run (env, model, agent, ...).
    ``keys``: the command line's; None (``train(cfg)`` from Python): the identity sections where
    ``cfg`` differs from the project's defaults."""
    def differs(key: str) -> bool:
        return _plain(OmegaConf.select(cfg, key)) != _plain(OmegaConf.select(saved, key))

    if keys is None:  # from Python: what differs from the project's defaults is what the caller overrode
        default = compose_config([])
        keys = [key for key in IDENTITY if _plain(cfg.get(key)) != _plain(default.get(key))]
    changed = []
    for key in keys:
        if _may_change(key):
            continue
        if key.split(".", 1)[0] in cfg:
            if differs(key):
                changed.append(key)
        elif any(differs(section) for section in IDENTITY if section in cfg):  # experiment=, say
            changed.append(key)
    return changed


def resume_config(cfg: DictConfig) -> tuple[DictConfig, Path, dict]:
    """The checkpoint's own config (the same run), with total_steps, eval.*, checkpoint.*,
    device, torch_threads from the command line, so ``resume=<dir> total_steps=200000`` extends
    a run; an override of the run's identity is refused, naming it."""
    state = load_checkpoint(cfg.resume, trusted=user_targets(cfg))
    saved = OmegaConf.create(state["config"])
    keys = _command_line_keys()
    changed = identity_changes(cfg, saved, keys)
    if changed:
        raise ConfigError(f"resume= continues the same run, but {changed} would change what it is; allowed: "
                          f"total_steps, eval.*, checkpoint.*, device, torch_threads, progress (or a new run "
                          "without resume=)")
    applied = [k for k in keys if _may_change(k) and k.split(".", 1)[0] not in ("resume", "hydra")] if keys is not None \
        else [k for k in ("total_steps", "eval", "checkpoint", "device", "torch_threads")
              if _plain(cfg.get(k)) != _plain(saved.get(k))]
    with open_dict(saved):
        for key in applied:
            OmegaConf.update(saved, key, _plain(OmegaConf.select(cfg, key)), merge=False, force_add=True)
        saved.progress = cfg.progress
        saved.resume = None
    if applied:
        log.info("resume: changed %s", {k: _plain(OmegaConf.select(saved, k)) for k in applied})
    step, phase = int(state["global_step"]), state.get("phase", "training")
    if step >= saved.total_steps and not (phase == "trained" and step == saved.total_steps):
        raise ConfigError(f"the checkpoint is at step {step} and total_steps = {saved.total_steps} "
                          f"(the run {'finished' if phase == 'evaluated' else 'is there'}); allowed: total_steps > "
                          f"{step} to continue")
    if phase == "trained" and step == saved.total_steps:
        log.info("resume: trained to step %d, not yet evaluated: running the final evaluation", step)
    return saved, Path(state["path"]).parent.parent, state


def prepare(cfg: DictConfig) -> tuple[DictConfig, Path, dict | None, Any]:
    """Every check that needs no env step: the common keys, the family's own, the device."""
    check_common(cfg)
    spec = lookup(cfg.agent.get("family"))
    run_dir, state = current_run_dir(cfg), None
    if cfg.get("resume"):
        if spec.run is not None:
            raise ConfigError(f"resume = {cfg.resume!r}, but agent.family = {cfg.agent.family!r} keeps no checkpoints "
                              "(a tabular run takes seconds); allowed: resume=null")
        cfg, run_dir, state = resume_config(cfg)
        check_common(cfg)
        spec = lookup(cfg.agent.get("family"))  # the checkpoint's own family (an SB3 run resumes as SB3)
    resolve_device(cfg.device)
    if spec.check is not None:
        spec.check(cfg)
    return cfg, run_dir, state, spec


@contextmanager
def writer_threads_quiet() -> Iterator[None]:
    """TensorBoard writes in a thread; on a full disk that thread dies with a traceback of its
    own, and the writer hands the same OSError to the run at its next write (one line, below)."""
    previous = threading.excepthook

    def hook(args: Any) -> None:
        if args.exc_type is not None and issubclass(args.exc_type, OSError) and args.exc_value.errno in MACHINE_REFUSALS:
            log.debug("writer thread: %s", args.exc_value)
            return
        previous(args)

    threading.excepthook = hook
    try:
        yield
    finally:
        threading.excepthook = previous


def train(cfg: DictConfig) -> float:
    """Train the configured agent; returns the final evaluation's mean game score (or return)."""
    if in_multirun() and not cfg.get("torch_threads"):
        with open_dict(cfg):  # parallel jobs: one thread each, no oversubscription
            cfg.torch_threads = 1
    if (not cfg.get("resume") and in_multirun() and cfg.get("skip_finished", True)
            and (current_run_dir(cfg) / "checkpoints" / "last.pt").is_file()
            and finished_result(current_run_dir(cfg)) is None):
        with open_dict(cfg):  # a requeued (preempted) sweep job: on from its own last.pt
            cfg.resume = str(current_run_dir(cfg))
        log.info("%s holds last.pt and no eval.json: resuming it", current_run_dir(cfg))
    cfg, run_dir, state, spec = prepare(cfg)
    if spec.run is not None:  # a family with its own run directory (the tabular solvers)
        return float(spec.run(cfg, run_dir)["return_mean"])
    done = finished_result(run_dir) if cfg.get("skip_finished", True) and state is None else None
    if done is not None:
        log.info("%s already holds eval.json: skipped (skip_finished=false to train again)", run_dir)
        return float(done["return_mean"])
    device = resolve_device(cfg.device)
    hooks = [Curriculum(cfg)] if cfg.get("curriculum") else []
    lock = RunDirLock(run_dir).acquire()  # one run per directory; stale .tmp files removed
    ctx = None
    try:
        with stop_on_signals(StopFlag()) as stop, writer_threads_quiet():
            seed_everything(cfg.seed)
            configure_process(cfg)
            ctx = RunContext(cfg, run_dir, device, state, hooks, stop)
            result = spec.train(ctx)
    except OSError as err:
        if isinstance(err, OrbCatchError) or err.errno not in MACHINE_REFUSALS:
            raise
        where = Path(err.filename) if err.filename else run_dir  # a TensorBoard write, say
        raise write_failure(err, where, run_dir / "checkpoints" / "last.pt") from err
    finally:
        if ctx is not None:
            ctx.close()
        lock.release()
    return float(result["return_mean"])


__all__ = ["USER_ERRORS", "RunStopped", "TrainingDiverged", "train"]
