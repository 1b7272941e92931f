"""The auxiliary state loss (orbcatch/dqn/aux_state.py): DQN from pixels that also predicts the
state vector.  The target stored with each frame is that frame's state (replayed exactly), the
agent with lambda = 0 is the textbook DQN to the bit, the aux head learns, and bad combinations
are refused in one line before any work."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from test_resume import same_tensors, stopped_then_resumed

from orbcatch.config.build import env_factory
from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.aux_state import AuxStateDQNAgent
from orbcatch.dqn.networks import small_cnn
from orbcatch.dqn.replay import ReplayBatch, ReplayMemory
from orbcatch.envs.orb_catch import OrbCatchEnv
from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.registry import load_agent
from orbcatch.tools.sanity import run_sanity
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
TINY = ["experiment=level2", "agent.aux_state_weight=1.0", "total_steps=240", "agent.learning_starts=100",
        "agent.batch_size=16", "agent.buffer_size=2000", "preprocess.resize=[36,36]", "eval.every_steps=0",
        "eval.episodes=1", "checkpoint.every_steps=0", "checkpoint.save_replay=true", "progress=false",
        "eval.video=false", "torch_threads=1", "agent.actor_learner=false"]


def test_state_vector_of_a_pixel_env_is_the_state_envs_observation():
    pixels, state = OrbCatchEnv(level=3, obs_type="pixels"), OrbCatchEnv(level=3, obs_type="state")
    _, _ = pixels.reset(seed=7)
    obs, _ = state.reset(seed=7)
    assert pixels.state_size == state.observation_space.shape[0] == 40
    for t in range(60):
        np.testing.assert_array_equal(pixels.state_vector(), obs)
        action = t % 3
        pixels.step(action)
        obs, *_ = state.step(action)


def test_the_stored_target_is_the_state_of_its_own_frame(tmp_path, compose_cfg):
    """A real run with two envs; then each column's first episode, and column 0's second (the env's
    own autoreset, no seed), is replayed with the stored actions: every stored x(s_t) equals the
    env's state before action t (an off-by-one fails from t = 0).  The checkpoint loads back."""
    cfg = compose_cfg([*TINY, "num_envs=2", "total_steps=400"], tmp_path / "run")
    train(cfg)
    state = load_checkpoint(tmp_path / "run")
    memory, checked = state["memory"], 0
    for col, episodes in ((0, 2), (1, 1)):
        aux, actions, is_transition = (memory[k][:, col] for k in ("aux", "actions", "is_transition"))
        env = env_factory(cfg)()
        env.reset(seed=int(cfg.seed) + col)  # SyncVectorEnv seeds env i with seed + i
        ends = np.flatnonzero(~is_transition)[:episodes]  # the final-state slots
        assert len(ends) == episodes and ends[0] > 10
        start = 0
        for end in ends:
            for i in range(start, end):
                np.testing.assert_array_equal(aux[i], env.unwrapped.state_vector())
                checked += 1
                _, _, terminated, truncated, _ = env.step(int(actions[i]))
            assert terminated or truncated
            env.reset()
            start = end + 1
        assert np.abs(aux[: ends[0]]).sum() > 0  # a real state, not zeros
    assert checked > 60
    agent, _ = load_agent(state, torch.device("cpu"))  # evaluate.py's path
    assert isinstance(agent, AuxStateDQNAgent) and agent.predict_state(memory["frames"][:4, 0][None]).shape == (1, 40)
    # benchmarks/aux_probe.py on the same run: R^2 <= 1 for every entry, the error a real mean
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from aux_probe import ENTRIES, probe

    res = probe(str(tmp_path / "run"), episodes=1)  # an entry constant over the episode has no R^2 (a still basket)
    assert res["frames"] > 10 and res["squared error"] > 0 and "orb 1 y" in res
    assert all(res[k] <= 1 for k in ENTRIES.values() if k in res)


def test_a_stopped_and_resumed_aux_run_is_bit_identical_to_the_straight_run(tmp_path, monkeypatch, compose_cfg):
    """SIGTERM mid-run, then resume=: the aux head, theta and the stored targets equal the straight run's."""
    runs = [*TINY, "total_steps=400", "checkpoint.every_steps=200"]
    train(compose_cfg(runs, tmp_path / "straight"))
    stopped_then_resumed(monkeypatch, compose_cfg, [*runs, "total_steps=400"], tmp_path / "resumed", kill_at=250)
    a, b = (load_checkpoint(tmp_path / name) for name in ("straight", "resumed"))
    for key in ("q_network", "aux_head"):
        same_tensors(a["agent"][key], b["agent"][key])
    np.testing.assert_array_equal(a["memory"]["aux"], b["memory"]["aux"])
    assert a["agent"]["updates"] == b["agent"]["updates"] > 0


def test_sanity_runs_its_checks_on_an_aux_config(compose_cfg):
    """The sanity tool's replay sample carries x(s), so the aux agent's update runs and learns."""
    cfg = compose_cfg([*TINY, "agent.target_update_interval=50"])
    results = {r.name: r.status for r in run_sanity(cfg, episodes=1, report=lambda line: None)}
    assert {k: v for k, v in results.items() if v != "INFO"} == {
        "config": "PASS", "plugins": "PASS", "overfit_batch": "PASS", "loss_decreases": "PASS", "target_network": "PASS"}


def test_the_run_logs_the_aux_loss_and_refuses_what_it_cannot_combine(tmp_path, compose_cfg):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    train(compose_cfg([*TINY, "total_steps=600", "agent.learning_starts=100"], tmp_path / "log"))
    ea = EventAccumulator(str(tmp_path / "log" / "tb"))
    ea.Reload()
    values = [e.value for e in ea.Scalars("losses/aux_state_loss")]
    assert values and all(np.isfinite(values)) and values[-1] > 0
    for extra, named in (("agent.actor_learner=true", "agent.actor_learner"), ("agent.impl=fast", "agent.impl"),
                         ("env.kwargs.obs_type=state", "obs_type"), ("agent.aux_state_weight=-1", "agent.aux_state_weight"),
                         ("agent.aux_state_weight=true", "agent.aux_state_weight"),
                         ("agent.aux_state_weight=inf", "agent.aux_state_weight"), ("model=mlp", "conv torso")):
        with pytest.raises(ConfigError, match=named) as err:
            train(compose_cfg([*TINY, extra], tmp_path / "bad"))
        assert "allowed" in str(err.value) and "\n" not in str(err.value)
        assert not (tmp_path / "bad" / "checkpoints").exists()


def _batch(rng, n=32, aux_dim=40):
    return ReplayBatch(obs=rng.integers(0, 256, (n, 4, 36, 36), dtype=np.uint8), actions=rng.integers(0, 3, n),
                       rewards=rng.standard_normal(n).astype(np.float32),
                       next_obs=rng.integers(0, 256, (n, 4, 36, 36), dtype=np.uint8),
                       dones=np.zeros(n, np.float32), discounts=np.full(n, 0.99, np.float32),
                       weights=np.ones(n, np.float32), indices=np.arange(n),
                       aux=rng.uniform(-1, 1, (n, aux_dim)).astype(np.float32))


def test_lambda_zero_is_the_textbook_dqn_and_the_head_learns():
    torch.manual_seed(0)
    net = small_cnn((4, 36, 36), 3)
    plain = DQNAgent(net, 3, double_dqn=True, lr=1e-3)
    torch.manual_seed(0)
    aux0 = AuxStateDQNAgent(small_cnn((4, 36, 36), 3), 3, aux_dim=40, aux_weight=0.0, double_dqn=True, lr=1e-3)
    rng = np.random.default_rng(0)
    batches = [_batch(rng) for _ in range(5)]
    for b in batches:
        plain.update(b)
        aux0.update(b)
    for p, q in zip(plain.q_network.parameters(), aux0.q_network.parameters(), strict=True):
        torch.testing.assert_close(p, q, rtol=0, atol=1e-6)
    # lambda = 1 on one fixed batch: the squared error of g(phi(s)) falls by over half in 60 steps
    torch.manual_seed(0)
    agent = AuxStateDQNAgent(small_cnn((4, 36, 36), 3), 3, aux_dim=40, aux_weight=1.0, lr=1e-3)
    first = float(agent.update(batches[0])["aux_loss"])
    for _ in range(60):
        last = float(agent.update(batches[0])["aux_loss"])
    assert last < 0.5 * first
    err = ((agent.predict_state(batches[0].obs) - batches[0].aux) ** 2).sum(1).mean()
    assert err == pytest.approx(float(agent.update(batches[0])["aux_loss"]), rel=0.05)


def test_memory_keeps_the_target_with_its_transition_and_checks_its_shape():
    mem = ReplayMemory(64, (2, 4, 4), np.uint8, frame_stack=2, n_step=1, aux_dim=3)
    for i in range(20):
        obs = np.full((1, 2, 4, 4), i, np.uint8)
        mem.add(obs, np.array([i % 3]), np.array([0.0]), obs + 1, np.array([False]), np.array([i % 7 == 6]),
                aux=np.full((1, 3), float(i), np.float32))
    batch = mem.sample(200)
    newest = batch.obs[:, -1, 0, 0].astype(np.float32)  # the frame's own step number
    np.testing.assert_array_equal(batch.aux, np.repeat(newest[:, None], 3, axis=1))
    assert [x is None for x in batch.minibatch(1, 4)] == [False] * 9
    with pytest.raises(ValueError, match="allowed: aux of shape"):
        mem.add(obs, np.array([0]), np.array([0.0]), obs, np.array([False]), np.array([False]))
