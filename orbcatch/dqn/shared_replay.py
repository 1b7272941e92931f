"""The replay memory and the policy weights in shared memory, for the actor/learner split.

``ReplayMemory`` (replay.py) keeps its whole state in numpy arrays.  ``SharedReplayMemory`` is
the same class with those arrays moved into one ``multiprocessing.shared_memory`` segment
(``/dev/shm/orbcatch-<pid>-...``): pickled to another process it carries the segment's *name*,
not the data, and the other process maps the same pages.  So the actor writes a transition
and the learner samples it with no copy in between, and the sampling semantics (frames
stored once, stacks rebuilt at sample time, n-step returns) are ReplayMemory's own code.

One lock orders ``add`` against ``sample``: without it the learner could gather the oldest
slot while the actor overwrites it (a torn frame stack).  Each process keeps its own copy of
the plain attributes (the sampling ``rng`` is the learner's; ``pos``/``written`` are arrays
and shared).

``SharedWeights``: theta as one flat float32 vector in shared memory with a version counter;
the learner ``publish``es, the actor ``pull``s when the version moved.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import secrets
import shutil
from multiprocessing import shared_memory
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from orbcatch.dqn.replay import ReplayMemory
from orbcatch.errors import ConfigError

PREFIX = "orbcatch-"  # /dev/shm/orbcatch-<pid of the run>-<token>
# the learner's start method: a fork server (preloaded once per run, then each learner is a cheap
# fork of a process that never ran a torch thread) where the platform has one, else spawn
CONTEXT = mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn")


AUTO_MIN_STEPS = 20_000  # auto: shorter runs do not repay the learner's start (a fork server, ~3 s)


def split_decision(cfg: DictConfig, device: str = "cpu", cores: int | None = None,
                   multirun: bool | None = None) -> tuple[bool, str]:
    """Whether the run uses the split, and why.  ``true``/``false`` are the user's; ``auto`` is on
    where it was measured to win (docs/benchmark.md, "Actor/learner split"): a single run (not a
    sweep's job, whose neighbours hold the other cores) from pixels, on the CPU, with at least two
    cores this process may use, of at least AUTO_MIN_STEPS steps and without prioritized replay.
    On CartPole it gained nothing (1.00x); on level-1 pixels 1.40x."""
    a = cfg.agent
    want = a.get("actor_learner", False)
    if want != "auto":
        return bool(want), "agent.actor_learner=" + str(want).lower()
    cores = len(os.sched_getaffinity(0)) if cores is None else cores
    multirun = _in_multirun() if multirun is None else multirun
    pixels = OmegaConf.select(cfg, "env.kwargs.obs_type") == "pixels" or OmegaConf.select(cfg, "env.family") == "atari"
    for ok, why in ((not multirun, "a sweep's job"), (str(device).startswith("cpu"), f"device {device}"),
                    (cores >= 2, f"{cores} core(s) for this process"), (pixels, "not a pixel run"),
                    (int(cfg.total_steps) >= AUTO_MIN_STEPS, f"total_steps < {AUTO_MIN_STEPS:,}"),
                    (not a.get("prioritized", False), "prioritized replay"),
                    (not a.get("aux_state_weight", 0), "the auxiliary state loss")):
        if not ok:
            return False, f"agent.actor_learner=auto: off ({why})"
    return True, f"agent.actor_learner=auto: on ({cores} cores, a single pixel run on the CPU; false: bit-identical reruns)"


def _in_multirun() -> bool:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def check_actor_learner(cfg: DictConfig) -> None:
    """The split's keys, one line each, before any work."""
    a = cfg.agent
    if a.get("actor_learner", False) not in (True, False, "auto"):
        raise ConfigError(f"agent.actor_learner = {a.actor_learner!r}; allowed: true, false or auto")
    if a.get("actor_learner", False) is not True:
        return
    if a.get("prioritized", False):
        raise ConfigError("agent.actor_learner = true with agent.prioritized = true: the sum tree is not in "
                          "shared memory; allowed: agent.prioritized=false or agent.actor_learner=false")
    for key in ("weight_sync_updates", "actor_lead"):
        value = a.get(key, 1)
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise ConfigError(f"agent.{key} = {value!r} is out of range; allowed: an integer >= 1")


class _Segment(shared_memory.SharedMemory):
    """A SharedMemory whose garbage collection tolerates numpy views that outlive it (the mapping
    then goes with the last view); Python 3.11's ``__del__`` only expects ``OSError``."""

    def __del__(self) -> None:
        try:
            self.close()
        except (OSError, BufferError):
            pass


class SharedArrays:
    """Named numpy arrays carved out of one shared-memory segment (64-byte aligned).

    Pickling sends ``(layout, name)``; unpickling maps the same segment (``attach``)."""

    def __init__(self, layout: dict[str, tuple[tuple[int, ...], str]], name: str | None = None) -> None:
        self.layout, offsets, size = layout, {}, 0
        for key, (shape, dtype) in layout.items():
            offsets[key] = size
            size += -(-int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize // 64) * 64
        self.owner = name is None
        if self.owner:
            free = shutil.disk_usage("/dev/shm").free if os.path.isdir("/dev/shm") else None
            if free is not None and size > 0.9 * free:
                raise ConfigError(f"agent.buffer_size: the shared replay memory needs {size / 2**30:.2f} GiB of "
                                  f"/dev/shm but {free / 2**30:.2f} GiB is free; allowed: a smaller "
                                  "agent.buffer_size, a larger /dev/shm (docker --shm-size) or agent.actor_learner=false")
            name = f"{PREFIX}{os.getpid()}-{secrets.token_hex(4)}"
        self.shm = _Segment(name=name, create=self.owner, size=max(size, 1))
        self.name = self.shm.name
        self.arrays = {key: np.ndarray(shape, dtype=dtype, buffer=self.shm.buf, offset=offsets[key])
                       for key, (shape, dtype) in layout.items()}

    def __reduce__(self) -> tuple[Any, ...]:
        return SharedArrays, (self.layout, self.name)

    def unlink(self) -> None:
        """Remove the segment's name (the owner, at the end of the run); the pages go with the
        last mapping.  A run killed with SIGKILL is cleaned up by multiprocessing's resource tracker."""
        if self.owner:
            try:
                self.shm.unlink()
            except FileNotFoundError:
                pass
            self.owner = False


def _layout(arrays: dict[str, np.ndarray]) -> dict[str, tuple[tuple[int, ...], str]]:
    return {key: (tuple(a.shape), a.dtype.str) for key, a in arrays.items()}


class SharedReplayMemory(ReplayMemory):
    """``ReplayMemory`` over arrays in shared memory; ``add``/``sample`` under one lock."""

    @classmethod
    def share(cls, memory: ReplayMemory) -> SharedReplayMemory:
        """The same memory (its settings and contents), its arrays moved into a shared segment."""
        if memory.tree is not None:
            raise ValueError("a prioritized memory cannot be shared (check_actor_learner refuses it)")
        if memory.aux_dim:
            raise ValueError("a memory with aux targets cannot be shared (check_aux_state refuses the split)")
        shared = cls.__new__(cls)
        shared.__dict__.update(memory.__dict__)
        own = {name: getattr(memory, name) for name in ReplayMemory._ARRAYS}
        shared.block, filled = SharedArrays(_layout(own)), bool(own["written"].any())
        for name, array in shared.block.arrays.items():
            if filled:  # a fresh segment is zeros already, as a fresh memory is
                array[...] = own[name]
            setattr(shared, name, array)
        shared.lock = CONTEXT.Lock()
        return shared

    def __getstate__(self) -> dict[str, Any]:  # the arrays travel as the segment's name
        return {k: v for k, v in self.__dict__.items() if k not in ReplayMemory._ARRAYS}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        for name, array in self.block.arrays.items():
            setattr(self, name, array)

    def add(self, *args: Any, **kwargs: Any) -> None:
        with self.lock:
            super().add(*args, **kwargs)

    def end_episodes(self, final_obs: np.ndarray) -> None:
        with self.lock:
            super().end_episodes(final_obs)

    def sample(self, batch_size: int, beta: float = 0.4) -> Any:
        with self.lock:
            return super().sample(batch_size, beta)

    def unlink(self) -> None:
        self.block.unlink()


def _tensors(network: torch.nn.Module) -> list[torch.Tensor]:
    return [t for t in network.state_dict().values() if t.is_floating_point()]  # views of the network's own


class SharedWeights:
    """theta, flat, in shared memory: ``publish`` (learner) copies in, ``pull`` (actor) copies out
    when the version has moved; the lock keeps a copy from being read half-written."""

    def __init__(self, network: torch.nn.Module) -> None:
        n = sum(t.numel() for t in _tensors(network))
        self.block = SharedArrays({"theta": ((n,), "<f4"), "version": ((1,), "<i8")})
        self.lock = CONTEXT.Lock()
        self.seen = 0

    @property
    def version(self) -> int:
        return int(self.block.arrays["version"][0])

    def publish(self, network: torch.nn.Module) -> None:
        flat, start = torch.from_numpy(self.block.arrays["theta"]), 0
        with self.lock, torch.no_grad():
            for t in _tensors(network):
                flat[start:start + t.numel()].copy_(t.reshape(-1))
                start += t.numel()
            self.block.arrays["version"][0] += 1

    def pull(self, network: torch.nn.Module) -> bool:
        """Load the newest published theta into ``network``; False when there is none newer."""
        if self.version == self.seen:
            return False
        flat, start = torch.from_numpy(self.block.arrays["theta"]), 0
        with self.lock, torch.no_grad():
            for t in _tensors(network):
                t.copy_(flat[start:start + t.numel()].view_as(t))
                start += t.numel()
            self.seen = self.version
        return True

    def unlink(self) -> None:
        self.block.unlink()
