"""The DQN a student reads is the textbook one; the speed path computes the same numbers.

* the textbook update (``zero_grad(); loss.backward(); step()`` with the agent's own optimizer)
  trains the agent that ``train.py`` builds -- the default (fast) one included;
* ``FastDQNAgent`` (flat theta, fused Adam, bursts) equals ``DQNAgent`` update for update;
* a student's subclass turns the speed path off (with a log line) and its override is used.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest
import torch
from torch.nn import functional as F

from orbcatch.config.compose import compose_config
from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.build import dqn_agent
from orbcatch.dqn.fast import FastDQNAgent, select_impl
from orbcatch.dqn.networks import mlp, small_cnn
from orbcatch.dqn.replay import ReplayBatch, ReplayMemory
from orbcatch.errors import ConfigError


def _memory(n: int = 600, seed: int = 0, prioritized: bool = False, n_step: int = 1) -> ReplayMemory:
    """A replay memory of ``n`` random CartPole-like transitions (4 floats), episodes of 50."""
    rng = np.random.default_rng(seed)
    memory = ReplayMemory(2000, (4,), np.float32, n_step=n_step, gamma=0.99, prioritized=prioritized, seed=seed)
    obs = rng.normal(size=(1, 4)).astype(np.float32)
    for t in range(n):
        nxt = rng.normal(size=(1, 4)).astype(np.float32)
        done = np.array([(t + 1) % 50 == 0])
        memory.add(obs, rng.integers(0, 2, 1), rng.normal(size=1).astype(np.float32), nxt, done, np.array([False]))
        obs = rng.normal(size=(1, 4)).astype(np.float32) if done[0] else nxt
    return memory


def _pair(**kwargs) -> tuple[DQNAgent, FastDQNAgent]:
    torch.manual_seed(0)
    net = mlp((4,), 2, (32, 32))
    state = {k: v.clone() for k, v in net.state_dict().items()}
    textbook = DQNAgent(net, 2, **kwargs)
    other = mlp((4,), 2, (32, 32))
    other.load_state_dict(state)
    return textbook, FastDQNAgent(other, 2, **kwargs)


def _assert_same_parameters(a: DQNAgent, b: DQNAgent, atol: float = 1e-6) -> None:
    for p, q in zip(a.q_network.parameters(), b.q_network.parameters()):
        torch.testing.assert_close(p, q, rtol=1e-5, atol=atol)


def test_the_textbook_update_trains_the_agent_train_py_builds():
    """Fails on the old code: there the optimizer held a flat theta whose .grad was None after
    zero_grad(), so the student's update left every parameter as it was."""
    cfg = compose_config(["experiment=cartpole_dqn"])
    agent = dqn_agent(cfg, (4,), 2, torch.device("cpu"))
    assert isinstance(agent, FastDQNAgent)  # the default: the speed path
    batch = _memory().sample(64)
    before = [p.detach().clone() for p in agent.q_network.parameters()]
    obs, actions = torch.as_tensor(batch.obs), torch.as_tensor(batch.actions)
    for _ in range(5):  # the four lines of every torch program, written by a student
        q = agent.q_network(obs).gather(1, actions.unsqueeze(1)).squeeze(1)
        loss = F.mse_loss(q, torch.as_tensor(batch.rewards))
        agent.optimizer.zero_grad()
        loss.backward()
        agent.optimizer.step()
    moved = [float((p.detach() - b).abs().max()) for p, b in zip(agent.q_network.parameters(), before)]
    assert min(moved) > 1e-4, moved  # every tensor changed
    out = agent.update(batch)  # and the agent's own update still works afterwards
    assert np.isfinite(float(out["td_loss"]))


@pytest.mark.parametrize("kwargs", [
    {"optimizer": "adam", "lr": 1e-3},
    {"optimizer": "rmsprop", "lr": 1e-3},
    {"optimizer": "adam", "lr": 1e-3, "double_dqn": True, "loss": "mse"},
    {"optimizer": "adam", "lr": 5e-2, "max_grad_norm": 0.1},  # the clipping branch runs
])
def test_fast_agent_equals_the_textbook_agent_update_for_update(kwargs):
    textbook, fast = _pair(**kwargs)
    memory = _memory()
    for _ in range(30):
        batch = memory.sample(32)
        a, b = textbook.update(batch), fast.update(batch)
        assert abs(a["grad_norm"] - b["grad_norm"]) <= 1e-4 * max(1.0, a["grad_norm"])
        torch.testing.assert_close(a["td_loss"], b["td_loss"], rtol=1e-5, atol=1e-6)
    _assert_same_parameters(textbook, fast)
    assert textbook.updates == fast.updates == 30


def test_a_burst_of_updates_equals_the_same_updates_one_by_one():
    """learn(): both draw the step's 16 minibatches of 32 at once; the textbook agent updates on
    them one by one, the fast one as a burst with one target-network pass -- the same numbers."""
    textbook, fast = _pair(lr=1e-3)
    memories = _memory(seed=3), _memory(seed=3)
    for _ in range(4):
        textbook.learn(memories[0], 16, 32)
        fast.learn(memories[1], 16, 32)
        textbook.sync_target()
        fast.sync_target()
    assert textbook.updates == fast.updates == 64
    _assert_same_parameters(textbook, fast)
    assert not torch.equal(next(textbook.q_network.parameters()), next(_pair(lr=1e-3)[0].q_network.parameters()))


def _frames(seed: int, n: int) -> ReplayBatch:
    rng = np.random.default_rng(seed)
    frames = lambda: rng.integers(0, 256, size=(n, 4, 36, 36), dtype=np.uint8)  # noqa: E731
    return ReplayBatch(frames(), rng.integers(0, 3, n), rng.normal(size=n).astype(np.float32), frames(),
                       (rng.random(n) < 0.1).astype(np.float32), np.full(n, 0.99**3, np.float32),
                       np.ones(n, np.float32), np.arange(n))


@pytest.mark.parametrize("n_updates", [1, 4])
def test_double_dqn_on_frames_scales_s_prime_once_for_both_networks_with_the_same_numbers(n_updates):
    """The main job's update (Double DQN, small_cnn, uint8 frames): the fast path converts s' to
    float once and feeds it to theta and theta^- (ConvQNetwork.scale / q_from_scaled); the textbook
    agent runs each network's own forward. The same TD losses and parameters, burst or not."""
    torch.manual_seed(0)
    net = small_cnn((4, 36, 36), 3)
    other = small_cnn((4, 36, 36), 3)
    other.load_state_dict(net.state_dict())
    kwargs = {"lr": 1e-3, "double_dqn": True, "max_grad_norm": 10.0}
    textbook, fast = DQNAgent(net, 3, **kwargs), FastDQNAgent(other, 3, **kwargs)
    calls = {"scale": 0}
    scale = type(other).scale

    def counting(self, obs):
        calls["scale"] += 1
        return scale(self, obs)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(type(other), "scale", counting)
        for step in range(6):
            batch = _frames(step, 16 * n_updates)
            expected = [textbook.update(batch.minibatch(k, n_updates)) for k in range(n_updates)][-1]
            calls["scale"] = 0
            out = fast.update_many(batch, n_updates)
            assert calls["scale"] == 1 + n_updates  # s' once for both networks, s once per update
            torch.testing.assert_close(out["td_loss"], expected["td_loss"], rtol=1e-5, atol=1e-6)
            if step == 2:
                textbook.sync_target(), fast.sync_target()
    _assert_same_parameters(textbook, fast, atol=1e-5)


def test_prioritized_replay_updates_match_and_priorities_move():
    textbook, fast = _pair(lr=1e-3)
    memories = _memory(prioritized=True, n_step=3), _memory(prioritized=True, n_step=3)
    for _ in range(10):
        textbook.learn(memories[0], 2, 32, beta=0.5)
        fast.learn(memories[1], 2, 32, beta=0.5)
    _assert_same_parameters(textbook, fast)
    assert memories[0].max_priority != 1.0  # the TD errors reached the sum tree


class HalvedTarget(DQNAgent):
    """A student's change: the bootstrap term halved (for the test only)."""

    def td_target(self, b):
        y = super().td_target(b)
        return 0.5 * y


def test_a_subclass_turns_the_speed_path_off_and_its_override_is_used(caplog):
    cfg = compose_config(["experiment=cartpole_dqn", f"agent.agent_class={__name__}.HalvedTarget"])
    with caplog.at_level(logging.INFO, logger="orbcatch"):
        agent = dqn_agent(cfg, (4,), 2, torch.device("cpu"))
    assert type(agent) is HalvedTarget
    assert "speed path off" in caplog.text and "HalvedTarget" in caplog.text
    b = agent.tensors(_memory().sample(8))
    torch.testing.assert_close(agent.td_target(b), 0.5 * DQNAgent.td_target(agent, b))
    with pytest.raises(ConfigError, match="agent.impl = 'fast' cannot be used"):
        select_impl("fast", HalvedTarget, agent.q_network)
    bad = compose_config(["experiment=cartpole_dqn", "agent.agent_class=torch.nn.Linear"])
    with pytest.raises(ConfigError, match="not a subclass of orbcatch.dqn.agent.DQNAgent"):
        dqn_agent(bad, (4,), 2, torch.device("cpu"))


def test_textbook_and_fast_checkpoints_say_which_they_are():
    textbook, fast = _pair(lr=1e-3)
    assert textbook.state_dict()["impl"] == "textbook" and fast.state_dict()["impl"] == "fast"
    with pytest.raises(ConfigError, match="agent.impl=fast to resume it"):
        textbook.load_state_dict(fast.state_dict())


def test_the_students_hand_written_double_dqn_equals_the_built_in_one():
    from examples.student.dqn import HandWrittenDoubleDQN

    torch.manual_seed(0)
    net = mlp((4,), 2, (16, 16))
    built_in = DQNAgent(net, 2, double_dqn=True)
    student = HandWrittenDoubleDQN(mlp((4,), 2, (16, 16)), 2)
    student.q_network.load_state_dict(built_in.q_network.state_dict())
    with torch.no_grad():  # theta != theta^-, so Double DQN's a* differs from DQN's
        for p in built_in.target_network.parameters():
            p.add_(0.3 * torch.randn_like(p))
    student.target_network.load_state_dict(built_in.target_network.state_dict())
    b = built_in.tensors(_memory(n_step=3).sample(256))
    torch.testing.assert_close(student.td_target(b), built_in.td_target(b), rtol=0, atol=0)
    plain = DQNAgent(mlp((4,), 2, (16, 16)), 2)
    plain.q_network.load_state_dict(built_in.q_network.state_dict())
    plain.target_network.load_state_dict(built_in.target_network.state_dict())
    assert float((plain.td_target(b) - built_in.td_target(b)).abs().max()) > 1e-3  # not DQN's target
