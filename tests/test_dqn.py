"""DQN: TD targets against hand computations, masks, target sync, epsilon schedule; each agent
check on the textbook DQNAgent and on its speed path FastDQNAgent alike."""

import numpy as np
import pytest
import torch

from orbcatch.dqn.agent import DQNAgent, td_target
from orbcatch.dqn.fast import FastDQNAgent
from orbcatch.dqn.networks import (
    RelationalBlock,
    SqueezeExcite,
    mlp,
    nature_cnn,
    relational_small_cnn,
    se_small_cnn,
    small_cnn,
)
from orbcatch.dqn.replay import ReplayBatch
from orbcatch.errors import ConfigError
from orbcatch.plugins import linear_schedule

AGENTS = pytest.mark.parametrize("agent_class", [DQNAgent, FastDQNAgent], ids=["textbook", "fast"])


def test_td_target_plain_dqn():
    # y = r + gamma * (1 - done) * max_a' Q_target(s', a')
    next_q = torch.tensor([[1.0, 5.0, 2.0], [3.0, 0.0, -1.0]])
    y = td_target(torch.tensor([1.0, -1.0]), torch.tensor([0.0, 0.0]), torch.tensor([0.9, 0.9]), next_q)
    assert y.tolist() == pytest.approx([1 + 0.9 * 5, -1 + 0.9 * 3])


def test_td_target_double_dqn_evaluates_the_online_argmax_with_the_target_net():
    next_q_target = torch.tensor([[1.0, 5.0, 2.0]])
    next_q_online = torch.tensor([[0.0, 1.0, 9.0]])  # online picks action 2
    y = td_target(torch.tensor([0.5]), torch.tensor([0.0]), torch.tensor([0.99]), next_q_target, next_q_online)
    assert y.item() == pytest.approx(0.5 + 0.99 * 2.0)


def test_td_target_n_step_uses_gamma_to_the_m():
    # a 3-step return G = 1 + 0.9 * 0 + 0.81 * 2 = 2.62, bootstrap with 0.9^3
    y = td_target(torch.tensor([2.62]), torch.tensor([0.0]), torch.tensor([0.9**3]), torch.tensor([[4.0, 1.0]]))
    assert y.item() == pytest.approx(2.62 + 0.729 * 4.0)


def test_terminated_cuts_the_bootstrap_truncated_does_not():
    next_q = torch.tensor([[10.0, 0.0], [10.0, 0.0]])
    dones = torch.tensor([1.0, 0.0])  # the memory stores dones = terminated only
    y = td_target(torch.tensor([1.0, 1.0]), dones, torch.tensor([0.5, 0.5]), next_q)
    assert y.tolist() == [1.0, 6.0]


def test_epsilon_schedule_table():
    table = [linear_schedule(1.0, 0.05, 1000, t) for t in (0, 250, 500, 1000, 5000)]
    assert table == pytest.approx([1.0, 0.7625, 0.525, 0.05, 0.05])


def _batch(n=8, obs_dim=4, seed=0):
    rng = np.random.default_rng(seed)
    return ReplayBatch(rng.normal(size=(n, obs_dim)).astype(np.float32), rng.integers(0, 2, n),
                       rng.normal(size=n).astype(np.float32), rng.normal(size=(n, obs_dim)).astype(np.float32),
                       np.zeros(n, np.float32), np.full(n, 0.99, np.float32), np.ones(n, np.float32), np.arange(n))


def _flat(net):
    return torch.cat([p.detach().flatten() for p in net.parameters()])


@AGENTS
def test_target_network_fixed_between_syncs_and_equal_after(agent_class):
    torch.manual_seed(0)
    agent = agent_class(mlp((4,), 2), 2, lr=1e-2)
    assert agent.target_lag() == 0.0
    before = _flat(agent.target_network).clone()
    for _ in range(3):
        agent.update(_batch())
    assert torch.equal(_flat(agent.target_network), before)  # theta^- kept fixed
    assert agent.target_lag() > 0
    agent.sync_target()
    assert agent.target_lag() == 0.0


@AGENTS
def test_polyak_sync_moves_tau_of_the_way(agent_class):
    torch.manual_seed(0)
    agent = agent_class(mlp((4,), 2), 2, lr=1e-2, tau=0.25)
    agent.update(_batch())
    online, target = _flat(agent.q_network), _flat(agent.target_network)
    agent.sync_target()
    torch.testing.assert_close(_flat(agent.target_network), target + 0.25 * (online - target))


@AGENTS
def test_update_reduces_the_loss_on_a_fixed_batch(agent_class):
    torch.manual_seed(0)
    agent = agent_class(mlp((4,), 2), 2, lr=1e-2, loss="mse")
    batch = _batch(32)
    losses = [float(agent.update(batch)["td_loss"]) for _ in range(200)]
    assert losses[-1] < 0.1 * losses[0]


@AGENTS
def test_greedy_and_random_actions(agent_class):
    agent = agent_class(mlp((4,), 3), 3, seed=0)
    obs = np.random.default_rng(0).normal(size=(64, 4)).astype(np.float32)
    np.testing.assert_array_equal(agent.act(obs, 0.0), agent.q_values(obs).argmax(1))
    random_actions = agent.act(obs, 1.0)
    assert set(random_actions.tolist()) == {0, 1, 2}


@pytest.mark.parametrize("factory, shape", [(nature_cnn, (4, 84, 84)), (small_cnn, (4, 84, 84)),
                                            (small_cnn, (64, 64, 3)), (se_small_cnn, (4, 84, 84)),
                                            (relational_small_cnn, (4, 84, 84)), (mlp, (40,))])
@pytest.mark.parametrize("dueling", [False, True])
def test_networks_map_uint8_batches_to_q_values(factory, shape, dueling):
    net = factory(shape, 3, dueling=dueling)
    dtype = torch.float32 if len(shape) == 1 else torch.uint8
    x = torch.zeros((5, *shape), dtype=dtype)
    assert net(x).shape == (5, 3)


def test_squeeze_excite_is_hu_et_al_eq_2_to_4_and_switches_a_channel_by_the_whole_frame():
    torch.manual_seed(0)
    se = SqueezeExcite(8, reduction=2)
    x = torch.rand(3, 8, 5, 7)
    z = x.mean(dim=(2, 3))
    gate = torch.sigmoid(se.excite.weight @ torch.relu(se.squeeze.weight @ z.T + se.squeeze.bias[:, None])
                         + se.excite.bias[:, None]).T
    assert torch.allclose(se(x), x * gate[:, :, None, None], atol=1e-6)
    # channel 0 at one pixel, gated by channel 1's mean over the whole map: the pixel's output
    # changes when only a far-away part of the frame changes
    with torch.no_grad():
        se.squeeze.weight.zero_(), se.squeeze.bias.zero_(), se.excite.weight.zero_(), se.excite.bias.zero_()
        se.squeeze.weight[0, 1] = 1.0
        se.excite.weight[0, 0] = 10.0
        se.excite.bias[0] = -5.0
        a = torch.zeros(1, 8, 5, 7)
        a[0, 0, 4, 6] = 1.0
        b = a.clone()
        b[0, 1, 0, :] = 1.0  # "the band": a row of channel 1 far from the pixel
        ya, yb = se(a)[0, 0, 4, 6].item(), se(b)[0, 0, 4, 6].item()
    assert ya == pytest.approx(1 / (1 + np.exp(5.0)), rel=1e-5) and yb == pytest.approx(
        1 / (1 + np.exp(5.0 - 10.0 * 7 / 35)), rel=1e-5)
    with pytest.raises(ValueError, match="model.reduction"):
        se_small_cnn((4, 84, 84), 3, reduction=0)


def test_relational_block_is_one_attention_step_and_an_mlp_over_the_positions():
    torch.manual_seed(0)
    block = RelationalBlock(5, dim=8, heads=1)
    x = torch.rand(2, 5, 3, 4)
    ys, xs = torch.meshgrid(torch.linspace(-1, 1, 3), torch.linspace(-1, 1, 4), indexing="ij")
    f = torch.cat([x, torch.stack([xs, ys]).expand(2, 2, 3, 4)], 1).flatten(2).transpose(1, 2)  # (2, 12, 7)
    e = f @ block.embed.weight.T + block.embed.bias
    a = torch.nn.functional.layer_norm(e, (8,), block.norm1.weight, block.norm1.bias)
    q, k, v = (a @ w.T + bias for w, bias in zip(block.attention.in_proj_weight.chunk(3),
                                                  block.attention.in_proj_bias.chunk(3)))
    attended = torch.softmax(q @ k.transpose(1, 2) / np.sqrt(8), dim=-1) @ v
    e = e + attended @ block.attention.out_proj.weight.T + block.attention.out_proj.bias
    e = e + block.mlp(torch.nn.functional.layer_norm(e, (8,), block.norm2.weight, block.norm2.bias))
    assert torch.allclose(block(x), e.transpose(1, 2).reshape(2, 8, 3, 4), atol=1e-5)


def test_relational_torso_lets_the_band_reach_the_bottom_of_the_map_where_small_cnn_cannot():
    """The torsos' 9x9 map of an 84x84 frame: its bottom row sees image rows 64-83 in small_cnn; the
    relational block gives it the band (rows 0-1)."""
    torch.manual_seed(0)
    grads = {}
    for factory in (small_cnn, relational_small_cnn):
        net = factory((4, 84, 84), 3)
        x = torch.rand(1, 4, 84, 84, requires_grad=True)
        features = net.torso(x.contiguous(memory_format=torch.channels_last))
        features.view(1, -1, 9, 9)[0, :, 8, 8].sum().backward()
        grads[factory.__name__] = x.grad[0, :, :2].abs().sum().item()
    assert grads["small_cnn"] == 0.0 and grads["relational_small_cnn"] > 1e-4
    with pytest.raises(ValueError, match="model.heads = 3 does not divide model.dim = 64"):
        relational_small_cnn((4, 84, 84), 3, heads=3)
    with pytest.raises(ValueError, match="model.dim = 0; allowed"):
        relational_small_cnn((4, 84, 84), 3, dim=0)


@AGENTS
def test_bad_agent_options_are_refused(agent_class):
    with pytest.raises(ConfigError, match="unknown agent.loss 'l1'; allowed: \\['huber', 'mse'\\]"):
        agent_class(mlp((4,), 2), 2, loss="l1")
    with pytest.raises(ConfigError, match="unknown agent.optimizer 'sgd'; allowed: \\['adam', 'rmsprop'\\]"):
        agent_class(mlp((4,), 2), 2, optimizer="sgd")
