"""The flat parameter vector of our DQN: the same numbers as the per-tensor library path."""

import copy

import torch
from torch import nn
from torch.nn import functional as F

from orbcatch.dqn.agent import DQNAgent
from orbcatch.dqn.flat_params import ALIGN, flatten_parameters
from orbcatch.dqn.networks import mlp, small_cnn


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


def test_our_update_equals_torch_adam_and_clip_grad_norm_per_tensor():
    """50 steps of DQNAgent (flat theta, fused Adam, clipping in Python) against the textbook
    per-tensor loop: zero_grad, backward, clip_grad_norm_, torch.optim.Adam."""
    torch.manual_seed(0)
    net = mlp((4,), 2, (16, 16))
    reference = copy.deepcopy(net)
    agent = DQNAgent(net, 2, lr=1e-2, max_grad_norm=0.05, adam_eps=1e-8)
    optimizer = torch.optim.Adam(reference.parameters(), lr=1e-2, eps=1e-8)
    clipped = 0
    for step in range(50):
        s, a, y = _data(step)
        _, _, norm = agent._gradient_step(s, a, y, None)
        loss = F.smooth_l1_loss(reference(s).gather(1, a).squeeze(1), y)
        optimizer.zero_grad()
        loss.backward()
        reference_norm = nn.utils.clip_grad_norm_(reference.parameters(), 0.05)
        optimizer.step()
        assert abs(norm - float(reference_norm)) < 1e-4 * max(1.0, norm)
        clipped += norm > 0.05
    assert clipped > 10  # the clipping branch ran
    for ours, theirs in zip(net.parameters(), reference.parameters()):
        torch.testing.assert_close(ours, theirs, rtol=1e-4, atol=1e-5)


def test_checkpoint_round_trip_keeps_theta_shared():
    torch.manual_seed(0)
    agent = DQNAgent(mlp((4,), 2, (8, 8)), 2, lr=1e-2)
    state = copy.deepcopy(agent.state_dict())
    other = DQNAgent(mlp((4,), 2, (8, 8)), 2, lr=1e-2)
    other.load_state_dict(state)
    s, a, y = _data()
    other._gradient_step(s, a, y, None)  # trains theta, hence the layers
    assert not torch.equal(other.q_network.hidden[0].weight, state["q_network"]["hidden.0.weight"])
    assert other.q_network.hidden[0].weight.data_ptr() == other.theta.data_ptr()
