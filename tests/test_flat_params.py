"""The flat parameter vector of the DQN speed path (orbcatch/dqn/flat_params.py, dqn/fast.py):
the same numbers as the textbook agent's per-tensor update."""

import copy

import numpy as np
import pytest
import torch
from torch.nn import functional as F

from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.fast import FastDQNAgent
from orbcatch.dqn.flat_params import ALIGN, flatten_parameters
from orbcatch.dqn.networks import mlp, small_cnn
from orbcatch.dqn.replay import ReplayBatch


def _data(seed=0):
    g = torch.Generator().manual_seed(seed)
    return torch.randn(64, 4, generator=g), torch.randint(0, 2, (64, 1), generator=g), torch.randn(64, generator=g)


def test_parameters_become_views_of_theta_and_backward_fills_theta_grad():
    torch.manual_seed(0)
    net = mlp((4,), 2, (8, 8))
    reference = copy.deepcopy(net)
    theta = flatten_parameters(net)
    sizes = [4 * 8, 8, 8 * 8, 8, 8 * 2, 2]
    assert [p.numel() for p in net.parameters()] == sizes
    assert theta.numel() == sum(-(-n // ALIGN) * ALIGN for n in sizes) == 160  # each tensor 64-byte aligned
    assert all(p.data_ptr() % 64 == 0 for p in net.parameters())
    s, a, y = _data()
    torch.testing.assert_close(net(s), reference(s), rtol=0, atol=0)  # same function
    for model in (net, reference):
        F.smooth_l1_loss(model(s).gather(1, a).squeeze(1), y).backward()
    for ours, theirs in zip(net.parameters(), reference.parameters()):
        assert ours.grad.untyped_storage().data_ptr() == theta.grad.untyped_storage().data_ptr()
        torch.testing.assert_close(ours.grad, theirs.grad, rtol=0, atol=0)
    grad_norm = torch.linalg.vector_norm(torch.cat([p.grad.reshape(-1) for p in reference.parameters()]))
    torch.testing.assert_close(torch.linalg.vector_norm(theta.grad), grad_norm)  # the padding adds 0
    with torch.no_grad():
        theta[0] = 42.0  # writing theta writes the layer's weight
    assert float(net.hidden[0].weight.detach()[0, 0]) == 42.0


def test_a_channels_last_conv_keeps_its_layout_and_values():
    torch.manual_seed(0)
    net = small_cnn((4, 64, 64), 3)
    reference = copy.deepcopy(net)
    flatten_parameters(net)
    weight = net.torso[0].weight
    assert weight.is_contiguous(memory_format=torch.channels_last)
    torch.testing.assert_close(weight, reference.torso[0].weight, rtol=0, atol=0)
    obs = torch.randint(0, 256, (2, 4, 64, 64), dtype=torch.uint8)
    torch.testing.assert_close(net(obs), reference(obs), rtol=0, atol=0)


def _batch(step: int) -> ReplayBatch:
    """A replay sample of 64 CartPole-like transitions; rewards large enough that the clipping runs."""
    rng = np.random.default_rng(step)
    n = 64
    return ReplayBatch(rng.normal(size=(n, 4)).astype(np.float32), rng.integers(0, 2, n),
                       rng.normal(size=n).astype(np.float32), rng.normal(size=(n, 4)).astype(np.float32),
                       (rng.random(n) < 0.1).astype(np.float32), np.full(n, 0.99, np.float32),
                       np.ones(n, np.float32), np.arange(n))


def test_the_fast_update_equals_the_textbook_agent_with_torch_adam_and_clip_grad_norm():
    """50 updates of FastDQNAgent (flat theta, fused Adam, clipping in Python) against the textbook
    DQNAgent (zero_grad, backward, clip_grad_norm_ per tensor, torch.optim.Adam): the same norms,
    the same parameters, the same target network after a sync."""
    torch.manual_seed(0)
    net = mlp((4,), 2, (16, 16))
    reference = copy.deepcopy(net)
    fast = FastDQNAgent(net, 2, lr=1e-2, max_grad_norm=0.05, adam_eps=1e-8)
    textbook = DQNAgent(reference, 2, lr=1e-2, max_grad_norm=0.05, adam_eps=1e-8)
    assert isinstance(textbook.optimizer, torch.optim.Adam) and not isinstance(textbook, FastDQNAgent)
    clipped = 0
    for step in range(50):
        ours, theirs = fast.update(_batch(step)), textbook.update(_batch(step))
        norm = ours["grad_norm"]
        assert abs(norm - theirs["grad_norm"]) < 1e-4 * max(1.0, norm)
        torch.testing.assert_close(ours["td_loss"], theirs["td_loss"], rtol=1e-4, atol=1e-6)
        clipped += norm > 0.05
    assert clipped > 10  # the clipping branch ran
    assert fast.updates == textbook.updates == 50
    for ours, theirs in zip(net.parameters(), reference.parameters()):
        torch.testing.assert_close(ours, theirs, rtol=1e-4, atol=1e-5)
    fast.sync_target(), textbook.sync_target()
    for ours, theirs in zip(fast.target_network.parameters(), textbook.target_network.parameters()):
        torch.testing.assert_close(ours, theirs, rtol=1e-4, atol=1e-5)


def test_checkpoint_round_trip_keeps_theta_shared():
    torch.manual_seed(0)
    agent = FastDQNAgent(mlp((4,), 2, (8, 8)), 2, lr=1e-2)
    state = copy.deepcopy(agent.state_dict())
    other = FastDQNAgent(mlp((4,), 2, (8, 8)), 2, lr=1e-2)
    other.load_state_dict(state)
    other.update(_batch(0))  # trains theta, hence the layers
    assert not torch.equal(other.q_network.hidden[0].weight, state["q_network"]["hidden.0.weight"])
    assert other.q_network.hidden[0].weight.data_ptr() == other.theta.data_ptr()


@pytest.mark.parametrize("shape", [(4, 40, 40), (40, 40, 3), (40, 40)], ids=["CHW", "HWC", "HW"])
def test_scale_gives_the_plain_formula_in_channels_last_for_every_input_layout(shape):
    """ConvQNetwork.scale reorders the bytes before converting them: the values of
    ``obs.float() / 255`` in (batch, C, H, W), laid out channels_last, the input left as it was."""
    net = small_cnn(shape, 3)
    obs = torch.randint(0, 256, (5, *shape), dtype=torch.uint8)
    before = obs.clone()
    x = net.scale(obs)
    plain = obs.float() / 255.0
    plain = plain.unsqueeze(1) if len(shape) == 2 else plain.permute(0, 3, 1, 2) if shape[-1] == 3 else plain
    assert x.shape == plain.shape and x.is_contiguous(memory_format=torch.channels_last)
    torch.testing.assert_close(x, plain, rtol=0, atol=1e-7)
    assert torch.equal(obs, before)
    floats = obs.float()  # float frames are not scaled in place either
    net.scale(floats)
    assert torch.equal(floats, before.float())
