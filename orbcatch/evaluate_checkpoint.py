"""Rebuild an agent from a checkpoint and evaluate it with the shared protocol."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from orbcatch import builders
from orbcatch.checkpoint import CheckpointError, load_checkpoint
from orbcatch.evaluation import evaluate
from orbcatch.run import write_json
from orbcatch.seeding import resolve_device
from orbcatch.video import write_video

log = logging.getLogger("orbcatch")


def policy_from_checkpoint(state: dict[str, Any], device) -> tuple[Any, DictConfig]:
    """``policy(obs_batch, epsilon) -> actions`` for the checkpoint's agent, and its run config."""
    cfg = OmegaConf.create(state["config"])
    family = cfg.agent.get("family")
    factory = builders.env_factory(cfg)
    env = factory()
    obs_shape, n_actions = env.observation_space.shape, int(env.action_space.n)
    env.close()
    if family in ("online", "nfq"):
        if family == "online":
            agent = builders.dqn_agent(cfg, obs_shape, n_actions, device)
        else:
            from orbcatch.agents.nfq import nfq_agent

            agent = nfq_agent(cfg, obs_shape, n_actions, device)
        try:
            agent.load_state_dict(state["agent"])
        except (KeyError, RuntimeError) as err:
            raise CheckpointError(f"checkpoint {state['path']!r} does not match its config's network "
                                  f"({type(err).__name__}: {str(err).splitlines()[0]})") from err
        return agent.act, cfg
    if family == "sb3":
        from orbcatch.agents.sb3_dqn import sb3_policy

        return sb3_policy(state, device), cfg
    raise CheckpointError(f"checkpoint {state['path']!r} holds agent family {family!r}; "
                          "allowed: online, nfq, sb3")


def with_env_set(run_cfg: DictConfig, env_set: list[str]) -> DictConfig:
    """The run's config with ``env.<key>=<value>`` changes for evaluation only, e.g.
    ``env_set=[kwargs.level.show_goal_cue=false]`` (the level-4 goal-cue test): the network is
    built from the training config, the evaluation env from the changed one."""
    if not env_set:
        return run_cfg
    bad = [item for item in env_set if "=" not in str(item)]
    if bad:
        raise ValueError(f"env_set = {list(env_set)} has items without '=': {bad}; allowed: "
                         "key=value pairs under env, e.g. env_set=[kwargs.level.show_goal_cue=false]")
    cfg = OmegaConf.create(OmegaConf.to_container(run_cfg))
    for item in env_set:
        key, value = str(item).split("=", 1)
        if OmegaConf.select(cfg.env, key, default="__missing__") == "__missing__":
            raise ValueError(f"env_set: env.{key} is not a key of the checkpoint's env config; allowed: "
                             "an existing key, e.g. kwargs.level.show_goal_cue")
        OmegaConf.update(cfg.env, key, yaml_value(value), merge=False)
    return cfg


def yaml_value(text: str) -> Any:
    import yaml

    return yaml.safe_load(text)


def evaluate_checkpoint(cfg: DictConfig) -> dict[str, Any]:
    if cfg.episodes < 1:
        raise ValueError(f"episodes = {cfg.episodes} is out of range; allowed: an integer >= 1")
    state = load_checkpoint(cfg.checkpoint, name=f"{cfg.which}.pt")
    device = resolve_device(cfg.device)
    act, run_cfg = policy_from_checkpoint(state, device)
    factory = builders.env_factory(with_env_set(run_cfg, cfg.get("env_set") or []))
    result = evaluate(lambda obs: act(obs, cfg.epsilon), factory, cfg.episodes, cfg.seed, cfg.video)
    ckpt = Path(state["path"])
    out = Path(cfg.out) if cfg.out else ckpt.parent.parent
    out.mkdir(parents=True, exist_ok=True)
    frames = result.pop("frames", None)
    if frames:
        write_video(frames[:400], out / f"eval_{ckpt.stem}.gif")
    result.update({"checkpoint": str(ckpt), "agent": state.get("agent_name"), "env_steps": state["global_step"]})
    write_json(result, out / f"eval_{ckpt.stem}.json")
    scores = np.array(result["scores"])
    print(f"\n{ckpt} ({result['agent']}, {run_cfg.env.id}, step {state['global_step']:,})")
    print("| episodes | mean | std | min | max | catch rate |\n|---|---|---|---|---|---|")
    rate = f"{result['catch_rate']:.1%}" if "catch_rate" in result else "-"
    print(f"| {len(scores)} | {scores.mean():.2f} | {scores.std():.2f} | {scores.min():.2f} | {scores.max():.2f} | {rate} |")
    print(f"wrote {out / f'eval_{ckpt.stem}.json'}")
    return result
