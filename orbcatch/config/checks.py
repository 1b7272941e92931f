"""Check a run's config before any expensive work: one clear error line per problem."""

from __future__ import annotations

from omegaconf import DictConfig, OmegaConf

from orbcatch.errors import ConfigError


def require(ok: bool, key: str, value, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key} = {value!r} is out of range; allowed: {allowed}")


def check_preset(cfg: DictConfig) -> None:
    """An ``experiment=`` preset is tuned for some agents and envs (``preset.requires``): combined
    with another (``experiment=cartpole_dqn agent=nfq``) its keys would not mean the same."""
    preset = cfg.get("preset") or {}
    for key, allowed in (preset.get("requires") or {}).items():
        value = OmegaConf.select(cfg, key)
        if value not in list(allowed):
            raise ConfigError(f"experiment={preset.get('name')} is a preset for {key} in {list(allowed)}, but "
                              f"{key} = {value!r}; allowed: one of {list(allowed)}, or drop experiment="
                              f"{preset.get('name')}")


def check_common(cfg: DictConfig) -> None:
    check_preset(cfg)
    require(isinstance(cfg.seed, int) and cfg.seed >= 0, "seed", cfg.seed, "an integer >= 0")
    require(isinstance(cfg.total_steps, int) and cfg.total_steps > 0, "total_steps", cfg.total_steps, "an integer > 0")
    require(isinstance(cfg.num_envs, int) and cfg.num_envs >= 1, "num_envs", cfg.num_envs, "an integer >= 1")
    require(cfg.eval.episodes >= 1, "eval.episodes", cfg.eval.episodes, "an integer >= 1")
    require(cfg.eval.every_steps >= 0, "eval.every_steps", cfg.eval.every_steps, "an integer >= 0 (0: at the end only)")
    require(0 <= cfg.eval.epsilon <= 1, "eval.epsilon", cfg.eval.epsilon, "in [0, 1]")
    require(cfg.checkpoint.every_steps >= 0, "checkpoint.every_steps", cfg.checkpoint.every_steps, "an integer >= 0")
    require(isinstance(cfg.get("keep_heap", True), bool), "keep_heap", cfg.get("keep_heap"), "true or false")
