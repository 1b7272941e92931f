"""The auxiliary state loss (orbcatch/dqn/aux_state.py): DQN from pixels that also predicts the
state vector.  The target stored with each frame is that frame's state (replayed exactly), the
agent with lambda = 0 is the textbook DQN to the bit, the aux head learns, and bad combinations
are refused in one line before any work."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from orbcatch.config.build import env_factory
from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.aux_state import AuxStateDQNAgent
from orbcatch.dqn.networks import small_cnn
from orbcatch.dqn.replay import ReplayBatch, ReplayMemory
from orbcatch.envs.orb_catch import OrbCatchEnv
from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.training import train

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
    """A real run; then episode 1 is replayed from its seed with the stored actions: every stored
    x(s_t) equals the env's state before action t (an off-by-one would fail from t = 1)."""
    cfg = compose_cfg(TINY, tmp_path / "run")
    train(cfg)
    memory = load_checkpoint(tmp_path / "run")["memory"]
    aux, actions, is_transition, t = (memory[k][:, 0] for k in ("aux", "actions", "is_transition", "t"))
    env = env_factory(cfg)()
    env.reset(seed=int(cfg.seed))
    first_end = int(np.flatnonzero(~is_transition)[0])  # the final-state slot of episode 1
    assert first_end > 10 and list(t[:first_end]) == list(range(first_end))
    for i in range(first_end):
        np.testing.assert_allclose(aux[i], env.unwrapped.state_vector(), atol=0, rtol=0)
        env.step(int(actions[i]))
    assert np.abs(aux[:first_end]).sum() > 0  # a real state, not zeros


def test_the_run_logs_the_aux_loss_and_refuses_what_it_cannot_combine(tmp_path, compose_cfg):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    train(compose_cfg([*TINY, "total_steps=600", "agent.learning_starts=100"], tmp_path / "log"))
    ea = EventAccumulator(str(tmp_path / "log" / "tb"))
    ea.Reload()
    values = [e.value for e in ea.Scalars("losses/aux_state_loss")]
    assert values and all(np.isfinite(values)) and values[-1] > 0
    for extra, named in (("agent.actor_learner=true", "agent.actor_learner"), ("agent.impl=fast", "agent.impl"),
                         ("env.kwargs.obs_type=state", "obs_type"), ("agent.aux_state_weight=-1", "agent.aux_state_weight")):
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
