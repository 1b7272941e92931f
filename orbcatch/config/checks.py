"""Check a run's config before any expensive work: one clear error line per problem."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml
from omegaconf import DictConfig, OmegaConf

from orbcatch.errors import CheckpointError, ConfigError


def require(ok: bool, key: str, value, allowed: str) -> None:
    if not ok:
        raise ConfigError(f"{key} = {value!r} is out of range; allowed: {allowed}")


def check_preset(cfg: DictConfig) -> None:
    """An ``experiment=`` preset is tuned for some agents and envs (``preset.requires``): combined
    with another (``experiment=cartpole_dqn agent=nfq``) its keys would not mean the same."""
    preset = cfg.get("preset") or {}
    want = preset.get("env")  # the level preset's own env: another one would get its budget silently
    base = OmegaConf.select(cfg, "env.kwargs.level.base", default=None)  # env=levelN sets base N
    have = f"level{base}" if base is not None else OmegaConf.select(cfg, "env.id")
    if want and have != want:
        raise ConfigError(f"experiment={preset.get('name')} is a preset for env={want}, got env={have}; allowed: "
                          f"drop env={have}, or change the level with env.kwargs.level.<field>=...")
    for key, allowed in (preset.get("requires") or {}).items():
        value = OmegaConf.select(cfg, key)
        if value not in list(allowed):
            raise ConfigError(f"experiment={preset.get('name')} is a preset for {key} in {list(allowed)}, but "
                              f"{key} = {value!r}; allowed: one of {list(allowed)}, or drop experiment="
                              f"{preset.get('name')}")


def is_int(value: Any, low: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= low


def is_number(value: Any, low: float, high: float) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and low <= value <= high


@lru_cache(maxsize=1)
def known_top_level_keys() -> frozenset[str]:
    """The top-level keys the project's config files define: conf/config.yaml's, the group
    names, and what any ``@package _global_`` file (presets, envs) sets."""
    conf = Path(__file__).resolve().parents[1] / "conf"  # orbcatch/conf (the checkout: a link to conf/)
    keys = set(yaml.safe_load((conf / "config.yaml").read_text())) | {"hydra", "experiment"}
    keys |= {d.name for d in conf.iterdir() if d.is_dir() and not d.name.startswith("__")}
    for path in conf.rglob("*.yaml"):
        text = path.read_text()
        if "@package _global_" in text:
            keys |= set(yaml.safe_load(text) or {})
    return frozenset(keys - {"defaults"})


def check_keys(cfg: DictConfig) -> None:
    """An unknown top-level key (``+foo=1``, a typo ``+totl_steps=5``) would be silently ignored."""
    unknown = sorted(set(cfg.keys()) - known_top_level_keys())
    if unknown:
        raise ConfigError(f"unknown config key(s) {unknown}; allowed: the keys of conf/config.yaml "
                          f"({', '.join(sorted(k for k in known_top_level_keys() if k != 'hydra'))})")


def check_common(cfg: DictConfig) -> None:
    """The keys every family reads, each named with its allowed values, before any work."""
    check_keys(cfg)
    check_preset(cfg)
    family = cfg.agent.get("family")
    if family != "tabular" and (cfg.env.get("family") == "tabular" or not cfg.env.get("id")):
        raise ConfigError(f"env={cfg.env.get('name', '?')} is a tabular world, but agent.family = {family!r} needs a "
                          "Gymnasium env (env.id); allowed: env=cartpole or env=level1..5, or a tabular agent "
                          "(agent=value_iteration, q_learning, ...)")
    if cfg.env.get("family") == "atari":  # ale-py missing, an unknown ALE id or ROM: one line, before any work
        from orbcatch.envs.atari import register_ale
        register_ale(str(cfg.env.id))
    require(is_int(cfg.seed, 0), "seed", cfg.seed, "an integer >= 0")
    require(is_int(cfg.total_steps, 1), "total_steps", cfg.total_steps, "an integer > 0")
    require(is_int(cfg.num_envs, 1), "num_envs", cfg.num_envs, "an integer >= 1")
    require(is_int(cfg.get("torch_threads", 0), 0), "torch_threads", cfg.get("torch_threads"),
            "an integer >= 0 (0: torch's default)")
    require(isinstance(cfg.device, str) and cfg.device, "device", cfg.device, "auto, cpu, cuda, cuda:N")
    e = cfg.eval
    require(is_int(e.episodes, 1), "eval.episodes", e.episodes, "an integer >= 1")
    require(is_int(e.seed, 0), "eval.seed", e.seed, "an integer >= 0")
    require(is_int(e.every_steps, 0), "eval.every_steps", e.every_steps, "an integer >= 0 (0: at the end only)")
    require(is_number(e.epsilon, 0, 1), "eval.epsilon", e.epsilon, "in [0, 1]")
    require(isinstance(e.video, bool), "eval.video", e.video, "true or false")
    stop = e.get("stop_at_threshold", False)
    require(isinstance(stop, bool), "eval.stop_at_threshold", stop, "true or false")
    if stop:
        family = OmegaConf.select(cfg, "agent.family")
        require(family in ("online", "sb3"), "eval.stop_at_threshold", stop,
                f"false for agent={OmegaConf.select(cfg, 'agent.name')} (true: the DQN agents and agent=sb3_dqn)")
        require(cfg.env.get("threshold") is not None, "eval.stop_at_threshold", stop,
                f"false: env {OmegaConf.select(cfg, 'env.id')} has no env.threshold (or set env.threshold=<score>)")
        require(not cfg.get("curriculum"), "eval.stop_at_threshold", stop,
                "false with a curriculum (its promotions are its own thresholds)")
        require(int(e.every_steps) > 0, "eval.stop_at_threshold", stop,
                "false with eval.every_steps=0 (no evaluation before the end)")
    require(is_int(e.get("video_every", 0), 0), "eval.video_every", e.get("video_every"),
            "an integer >= 0 (0: only the final evaluation's GIF)")
    require(is_int(cfg.checkpoint.every_steps, 0), "checkpoint.every_steps", cfg.checkpoint.every_steps,
            "an integer >= 0")
    require(isinstance(cfg.checkpoint.save_replay, bool), "checkpoint.save_replay", cfg.checkpoint.save_replay,
            "true or false")
    for key in ("keep_heap", "progress", "skip_finished"):
        require(isinstance(cfg.get(key, True), bool), key, cfg.get(key), "true or false")
    require(cfg.get("resume") is None or isinstance(cfg.resume, str), "resume", cfg.get("resume"),
            "null or a run directory / checkpoint file")
    trusted = cfg.get("trusted_targets") or []
    require(OmegaConf.is_list(trusted) or isinstance(trusted, list), "trusted_targets", trusted,
            "a list of dotted paths, e.g. [my_net.MyNet]")


# --- what a stored config may build ---------------------------------------------------------
OWN_PACKAGES = ("orbcatch.", "examples.")
DOTTED_KEYS = ("agent.family", "agent.agent_class")  # import paths that are not `_target_`s


def config_targets(node: Any, prefix: str = "") -> list[tuple[str, str]]:
    """``(key, dotted path)`` of every ``_target_`` (and agent.family/agent_class) in a plain config."""
    found: list[tuple[str, str]] = []
    if isinstance(node, dict):
        for key, value in node.items():
            path = f"{prefix}{key}"
            if key == "_target_" and isinstance(value, str) and value:
                found.append((path, value))
            elif path in DOTTED_KEYS and isinstance(value, str) and "." in value:
                found.append((path, value))
            elif path == "env.id" and isinstance(value, str) and ":" in value:  # gym.make imports the module
                found.append((path, value.split(":", 1)[0] + "."))
            else:
                found.extend(config_targets(value, path + "."))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            found.extend(config_targets(value, f"{prefix}{i}."))
    return found


def is_own(path: str) -> bool:
    """A class or function defined in orbcatch.* or examples.* (not one they import: the
    object's own ``__module__`` counts, so ``orbcatch.x.torch.load`` is torch's)."""
    if not path.startswith(OWN_PACKAGES):
        return False
    if path.endswith("."):  # a module (gym's "module:Env" id)
        return True
    try:
        from hydra.utils import get_object

        obj = get_object(path)  # imports orbcatch/examples modules only
    except Exception:
        return True  # not importable: building it fails later with its own one-line error
    if isinstance(obj, type) or callable(obj):
        return str(getattr(obj, "__module__", "") or "").startswith(OWN_PACKAGES)
    return type(obj).__module__.startswith(OWN_PACKAGES)  # an orbcatch.registry.AgentSpec


def check_targets(config: Any, trusted: Any, where: str) -> None:
    """Refuse a stored config whose ``_target_``s (or dotted agent paths) name anything but the
    project's own classes, unless the user trusts them (``trusted_targets=[...]`` or the same
    value on their command line): a checkpoint from someone else must not choose what runs."""
    plain = OmegaConf.to_container(config, resolve=False) if OmegaConf.is_config(config) else config
    allowed = {str(t).rstrip(".") for t in (trusted or ())}
    for key, path in config_targets(plain):
        if path.rstrip(".") in allowed or is_own(path):
            continue
        shown = path.rstrip(".")
        raise CheckpointError(f"{where}: {key} = {shown!r} is not one of orbcatch's own classes and a checkpoint "
                              f"must not choose what runs; allowed: orbcatch.* or examples.*, or trusted_targets="
                              f"[{shown}] if you trust this file")


def user_targets(cfg: Any) -> list[str]:
    """The dotted paths the user's own config names (their command line and the project's
    files): a resume or an evaluation may build these from a checkpoint."""
    plain = OmegaConf.to_container(cfg, resolve=False) if OmegaConf.is_config(cfg) else dict(cfg or {})
    own = [path for _, path in config_targets({k: v for k, v in plain.items() if k != "hydra"})]
    return own + [str(t) for t in (plain.get("trusted_targets") or [])]
