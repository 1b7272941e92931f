"""Where a training run's time goes: wall-clock per call of the loop's parts, per env step.

    python -m benchmarks.profile_loop experiment=cartpole_dqn model.hidden_sizes=[64,64] total_steps=20000
    python -m benchmarks.profile_loop env=level1 total_steps=8000 agent.learning_starts=1000

Wraps the agents' ``act / learn / update_many / sync_target``, ``ReplayMemory.add / sample``,
the vector env's ``step`` and the run context's logging and evaluation with ``perf_counter`` (no profiler overhead, unlike
cProfile, which inflates Python-heavy parts), runs ``benchmarks.job`` (our DQN, one torch thread)
and prints seconds, calls and microseconds per env step and per call.
"""

from __future__ import annotations

import collections
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym  # noqa: E402

from benchmarks import job  # noqa: E402
from orbcatch.dqn.agent import DQNAgent  # noqa: E402
from orbcatch.dqn.fast import FastDQNAgent  # noqa: E402
from orbcatch.dqn.replay import ReplayMemory  # noqa: E402
from orbcatch.experiment.context import RunContext  # noqa: E402

PARTS = [(DQNAgent, "act"), (DQNAgent, "learn"), (FastDQNAgent, "learn"), (FastDQNAgent, "update_many"),
         (DQNAgent, "sync_target"), (DQNAgent, "__init__"), (ReplayMemory, "add"), (ReplayMemory, "sample"),
         (gym.vector.SyncVectorEnv, "step"), (RunContext, "tick"), (RunContext, "maybe_evaluate"),
         (RunContext, "log_episodes"), (RunContext, "log_learner")]


def timed(cls: type, name: str, seconds: dict, calls: collections.Counter) -> None:
    original, key = cls.__dict__.get(name), f"{cls.__name__}.{name}"
    if original is None:  # inherited: the base class's wrapper times it
        return

    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return original(*args, **kwargs)
        finally:
            seconds[key] += time.perf_counter() - start
            calls[key] += 1

    setattr(cls, name, wrapper)


def main(overrides: list[str]) -> None:
    seconds, calls = collections.defaultdict(float), collections.Counter()
    for cls, name in PARTS:
        timed(cls, name, seconds, calls)
    with tempfile.TemporaryDirectory() as tmp:
        job.main(f"{tmp}/job.json", f"{tmp}/run", ["agent=dqn", "progress=false", "torch_threads=1",
                                                    "eval.video=false", "checkpoint.every_steps=0", *overrides])
        result = json.loads(Path(tmp, "job.json").read_text())
    steps = result["env_steps"]
    print(f"{steps:,} env steps, {result['train_seconds']:.1f} s training: "
          f"{result['train_seconds'] / steps * 1e6:.0f} us per env step (evaluations left out)")
    for key, spent in sorted(seconds.items(), key=lambda kv: -kv[1]):
        print(f"  {key:28s} {spent:7.2f} s {calls[key]:8d} calls {spent / steps * 1e6:8.1f} us/step "
              f"{spent / calls[key] * 1e6:10.1f} us/call")


if __name__ == "__main__":
    main(sys.argv[1:])
