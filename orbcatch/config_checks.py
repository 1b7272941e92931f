"""Check a run's config before any expensive work: one clear error line per problem."""

from __future__ import annotations

from omegaconf import DictConfig

from orbcatch.agents.dqn import LOSSES, OPTIMIZERS


class ConfigError(ValueError):
    """A config value out of range; the message names the key and the allowed values."""


def _require(ok: bool, key: str, value, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key} = {value!r} is out of range; allowed: {allowed}")


def check_common(cfg: DictConfig) -> None:
    _require(isinstance(cfg.seed, int) and cfg.seed >= 0, "seed", cfg.seed, "an integer >= 0")
    _require(isinstance(cfg.total_steps, int) and cfg.total_steps > 0, "total_steps", cfg.total_steps, "an integer > 0")
    _require(isinstance(cfg.num_envs, int) and cfg.num_envs >= 1, "num_envs", cfg.num_envs, "an integer >= 1")
    _require(cfg.eval.episodes >= 1, "eval.episodes", cfg.eval.episodes, "an integer >= 1")
    _require(cfg.eval.every_steps >= 0, "eval.every_steps", cfg.eval.every_steps, "an integer >= 0 (0: at the end only)")
    _require(0 <= cfg.eval.epsilon <= 1, "eval.epsilon", cfg.eval.epsilon, "in [0, 1]")
    _require(cfg.checkpoint.every_steps >= 0, "checkpoint.every_steps", cfg.checkpoint.every_steps, "an integer >= 0")
    _require(isinstance(cfg.get("keep_heap", True), bool), "keep_heap", cfg.get("keep_heap"), "true or false")


def check_dqn(cfg: DictConfig) -> None:
    a = cfg.agent
    _require(a.lr > 0, "agent.lr", a.lr, "> 0")
    _require(0 <= a.gamma <= 1, "agent.gamma", a.gamma, "in [0, 1]")
    _require(a.batch_size >= 1, "agent.batch_size", a.batch_size, "an integer >= 1")
    _require(a.buffer_size >= 1, "agent.buffer_size", a.buffer_size, "an integer >= 1")
    if a.batch_size > a.buffer_size:
        raise ConfigError(f"agent.batch_size = {a.batch_size} is larger than agent.buffer_size = "
                          f"{a.buffer_size}; allowed: batch_size <= buffer_size")
    _require(a.learning_starts >= 0, "agent.learning_starts", a.learning_starts, "an integer >= 0")
    _require(a.train_freq >= 1, "agent.train_freq", a.train_freq, "an integer >= 1")
    _require(a.gradient_steps >= 1, "agent.gradient_steps", a.gradient_steps, "an integer >= 1")
    _require(a.target_update_interval >= 1, "agent.target_update_interval", a.target_update_interval, "an integer >= 1")
    _require(0 < a.tau <= 1, "agent.tau", a.tau, "in (0, 1]")
    _require(0 < a.exploration_fraction <= 1, "agent.exploration_fraction", a.exploration_fraction, "in (0, 1]")
    for key in ("initial_epsilon", "final_epsilon"):
        _require(0 <= a[key] <= 1, f"agent.{key}", a[key], "in [0, 1]")
    _require(a.loss in LOSSES, "agent.loss", a.loss, str(list(LOSSES)))
    _require(a.optimizer in OPTIMIZERS, "agent.optimizer", a.optimizer, str(list(OPTIMIZERS)))
    _require(a.max_grad_norm is None or a.max_grad_norm > 0, "agent.max_grad_norm", a.max_grad_norm, "> 0 or null")
    _require(a.n_step >= 1, "agent.n_step", a.n_step, "an integer >= 1")
    _require(0 <= a.per_alpha <= 1, "agent.per_alpha", a.per_alpha, "in [0, 1]")
    _require(0 <= a.per_beta0 <= 1, "agent.per_beta0", a.per_beta0, "in [0, 1]")
