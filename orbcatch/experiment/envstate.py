"""Env state as plain data, so a resumed run goes on inside the very episodes it was in.

``snapshot(envs)`` walks each env's wrapper chain down to the base env and keeps every
attribute that is plain data (numbers, strings, arrays, tuples, lists and deques of these,
numpy Generators as their state); ``restore(envs, snap)`` writes them back.  Spaces, specs,
functions and the inner env are structure, not state, and are skipped.  An env whose base
holds anything else (a physics engine's space, say) is not captured -- ``snapshot`` returns
None and the resumed run starts new episodes (seeded ``seed + step``), as it always has.  An
env (or wrapper) may take charge of its own state with ``get_state()`` / ``set_state(state)``.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import gymnasium as gym
import numpy as np

SKIP = {"env", "_saved_kwargs", "spec", "metadata", "render_mode", "_cached_spec", "_action_space",
        "_observation_space", "action_space", "observation_space", "single_action_space",
        "single_observation_space", "env_fns", "envs", "screen", "clock", "_np_random_seed",
        "episode_start_time", "time_queue", "_window"}
UNSUPPORTED = object()


def _encode(value: Any) -> Any:
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (np.ndarray, np.generic)):
        return value.copy() if isinstance(value, np.ndarray) and value.dtype.kind in "biuf" else \
            value if isinstance(value, np.generic) else UNSUPPORTED
    if isinstance(value, np.random.Generator):
        return {"__generator__": value.bit_generator.state}
    if isinstance(value, deque):
        items = [_encode(v) for v in value]
        return UNSUPPORTED if any(i is UNSUPPORTED for i in items) else {"__deque__": items, "maxlen": value.maxlen}
    if isinstance(value, (tuple, list)):
        items = [_encode(v) for v in value]
        if any(i is UNSUPPORTED for i in items):
            return UNSUPPORTED
        return tuple(items) if isinstance(value, tuple) else items
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        items = {k: _encode(v) for k, v in value.items()}
        return UNSUPPORTED if any(i is UNSUPPORTED for i in items.values()) else {"__dict__": items}
    return UNSUPPORTED


def _decode(value: Any, current: Any) -> Any:
    if isinstance(value, dict) and "__generator__" in value:
        gen = current if isinstance(current, np.random.Generator) else np.random.default_rng()
        gen.bit_generator.state = value["__generator__"]
        return gen
    if isinstance(value, dict) and "__deque__" in value:
        return deque([_decode(v, None) for v in value["__deque__"]], maxlen=value["maxlen"])
    if isinstance(value, dict) and "__dict__" in value:
        return {k: _decode(v, None) for k, v in value["__dict__"].items()}
    if isinstance(value, tuple):
        return tuple(_decode(v, None) for v in value)
    if isinstance(value, list):
        return [_decode(v, None) for v in value]
    if isinstance(value, np.ndarray):
        return value.copy()
    return value


def _is_structure(value: Any) -> bool:
    return isinstance(value, (gym.Space, gym.Env, type)) or callable(value)


def _layer_state(layer: Any, is_base: bool) -> dict[str, Any] | None:
    if callable(getattr(layer, "get_state", None)) and callable(getattr(layer, "set_state", None)):
        return {"__own__": layer.get_state()}
    state = {}
    for key, value in vars(layer).items():
        if key in SKIP or _is_structure(value):
            continue
        encoded = _encode(value)
        if encoded is UNSUPPORTED:
            if is_base:
                return None  # the base env keeps state we cannot see as data
            continue  # a wrapper's bookkeeping object (its own queue of timings, say)
        state[key] = encoded
    return state


def _layers(env: gym.Env) -> list[Any]:
    layers = [env]
    while isinstance(layers[-1], gym.Wrapper):
        layers.append(layers[-1].env)
    return layers


def snapshot_env(env: gym.Env) -> list[dict[str, Any]] | None:
    layers = _layers(env)
    states = [_layer_state(layer, i == len(layers) - 1) for i, layer in enumerate(layers)]
    return None if any(s is None for s in states) else states


def restore_env(env: gym.Env, states: list[dict[str, Any]]) -> None:
    layers = _layers(env)
    if len(layers) != len(states):
        raise ValueError(f"the env has {len(layers)} layers, the snapshot {len(states)}")
    for layer, state in zip(layers, states, strict=True):
        if "__own__" in state:
            layer.set_state(state["__own__"])
            continue
        for key, value in state.items():
            setattr(layer, key, _decode(value, getattr(layer, key, None)))


def snapshot(envs: Any, obs: np.ndarray | None = None) -> dict[str, Any] | None:
    """The vector env's (or single env's) state and the loop's current observation, or None."""
    members = list(getattr(envs, "envs", [envs]))
    states = [snapshot_env(e) for e in members]
    if any(s is None for s in states):
        return None
    vec = _layer_state(envs, False) if hasattr(envs, "envs") else {}
    return {"envs": states, "vector": vec, "obs": None if obs is None else np.array(obs)}


def restore(envs: Any, snap: dict[str, Any]) -> np.ndarray | None:
    """Write a snapshot back into freshly reset envs; returns the saved observation."""
    members = list(getattr(envs, "envs", [envs]))
    if len(members) != len(snap["envs"]):
        raise ValueError(f"{len(members)} envs, the snapshot has {len(snap['envs'])}")
    for env, states in zip(members, snap["envs"], strict=True):
        restore_env(env, states)
    for key, value in (snap.get("vector") or {}).items():
        setattr(envs, key, _decode(value, getattr(envs, key, None)))
    return snap.get("obs")
