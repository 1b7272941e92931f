"""Replay memory per transition, ours against SB3's ``ReplayBuffer``, for the same pixel pipeline.

    python -m benchmarks.replay_bytes                      # 84x84 gray, stack of 4 (the Nature DQN input)
    python -m benchmarks.replay_bytes preprocess=gray64_stack4

Builds both memories for ``agent.buffer_size`` transitions (default 1,000 here: the figure is per
transition, so the size does not matter) of OrbCatch level 1 and prints bytes per transition and
the ratio to one 84x84 frame (7,056 bytes; the issue's bound is 1.1 x that).
"""

from __future__ import annotations

import sys

import torch
from stable_baselines3.common.vec_env import DummyVecEnv

from orbcatch.baselines.sb3_dqn import build_model, replay_bytes_per_transition
from orbcatch.config.build import env_factory
from orbcatch.config.compose import compose_config
from orbcatch.dqn.build import replay_memory


def main(overrides: list[str]) -> dict[str, float]:
    cfg = compose_config(["agent=sb3_dqn", "env=level1", "preprocess=gray84_stack4", "agent.buffer_size=1000",
                          *overrides])
    venv = DummyVecEnv([env_factory(cfg)])
    space = venv.observation_space
    ours = replay_memory(cfg, space, 1).bytes_per_transition
    theirs = replay_bytes_per_transition(build_model(cfg, venv, torch.device("cpu"), warn=False))
    frame = 84 * 84
    print(f"observation {space.shape} {space.dtype}, buffer of {cfg.agent.buffer_size:,} transitions")
    print(f"  ours (orbcatch.dqn.replay.ReplayMemory): {ours:9,.0f} bytes per transition = {ours / frame:.3f} x 7,056")
    print(f"  SB3 ReplayBuffer:                   {theirs:9,.0f} bytes per transition = {theirs / frame:.3f} x 7,056")
    print(f"  SB3 / ours: {theirs / ours:.1f}x")
    venv.close()
    return {"ours": ours, "sb3": theirs}


if __name__ == "__main__":
    main(sys.argv[1:])
