"""The SB3 DQN adapter: our keys map onto SB3's, same networks, a tiny run writes our run directory."""

from __future__ import annotations

import json
import logging

import numpy as np
import torch

from orbcatch import builders
from orbcatch.baselines.sb3_dqn import build_model, replay_bytes_per_transition, sb3_arguments
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.tools.evaluate import policy_from_checkpoint
from orbcatch.training import train
from tests.test_train import TINY_CARTPOLE, compose_cfg


def n_params(module: torch.nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


def test_our_cartpole_settings_map_one_to_one():
    policy, kw, warnings = sb3_arguments(compose_cfg(["agent=sb3_dqn", "env=cartpole"]))
    assert policy == "MlpPolicy" and kw["policy_kwargs"]["net_arch"] == [256, 256] and warnings == []
    assert (kw["learning_rate"], kw["batch_size"], kw["buffer_size"], kw["learning_starts"]) == (2.3e-3, 64, 100000, 1000)
    assert (kw["train_freq"], kw["gradient_steps"], kw["target_update_interval"]) == (256, 128, 10)
    assert (kw["exploration_fraction"], kw["exploration_final_eps"], kw["max_grad_norm"]) == (0.16, 0.04, 10.0)
    assert kw["policy_kwargs"]["optimizer_kwargs"] == {"eps": 1.5e-4}


def test_settings_sb3_lacks_are_logged_as_warnings(caplog):
    cfg = compose_cfg(["agent=sb3_dqn", "env=cartpole", "agent.double_dqn=true", "agent.prioritized=true",
                       "agent.loss=mse", "model.dueling=true"])
    with caplog.at_level(logging.WARNING, logger="orbcatch"):
        venv = _venv(cfg)
        build_model(cfg, venv, torch.device("cpu"))
    lines = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(lines) == 4 and all(line.startswith("sb3_dqn differs from our DQN") for line in lines)


def _venv(cfg):
    from stable_baselines3.common.vec_env import DummyVecEnv

    return DummyVecEnv([builders.env_factory(cfg)])


def test_same_networks_as_ours_and_replay_bytes_beside_ours():
    cfg = compose_cfg(["agent=sb3_dqn", "env=cartpole"])
    model = build_model(cfg, _venv(cfg), torch.device("cpu"))
    assert n_params(model.q_net) == n_params(builders.q_network(cfg, (4,), 2)) == 67586
    pix = compose_cfg(["agent=sb3_dqn", "env=level1", "model=nature_cnn", "preprocess=gray84_stack4",
                       "agent.buffer_size=1000"])
    model = build_model(pix, _venv(pix), torch.device("cpu"))
    assert n_params(model.q_net) == n_params(builders.q_network(pix, (4, 84, 84), 3))
    ours = builders.replay_memory(pix, model.observation_space, 1).bytes_per_transition
    assert ours <= 1.1 * 84 * 84 < 2 * 4 * 84 * 84 <= replay_bytes_per_transition(model)


def test_tiny_sb3_run_writes_the_standard_run_directory(tmp_path):
    overrides = [o for o in TINY_CARTPOLE if not o.startswith("agent.")]
    score = train(compose_cfg(["agent=sb3_dqn", *overrides, "total_steps=400", "agent.learning_starts=100",
                               "agent.train_freq=2", "agent.gradient_steps=1", "agent.buffer_size=1000",
                               "agent.target_update_interval=50", "eval.every_steps=200"], tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"] and result["env_steps"] == 400  # the budget, not a rollout more
    assert [h["step"] for h in result["history"]] == [200, 400] and result["updates"] == 149  # steps 102, 104, ..., 398
    assert (tmp_path / "checkpoints" / "last.pt").is_file() and (tmp_path / "checkpoints" / "best.pt").is_file()
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(tmp_path / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    assert {"charts/episodic_return", "charts/episodic_game_score", "losses/td_loss", "eval/return_mean"} \
        <= set(acc.Tags()["scalars"])
    act, _ = policy_from_checkpoint(load_checkpoint(tmp_path), torch.device("cpu"))
    assert act(np.zeros((2, 4), np.float32), 0.0).shape == (2,)
