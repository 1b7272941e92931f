"""Tree-based fitted Q-iteration: exact iterations on a hand-checkable chain, a tiny run, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.fitted_q.pattern_set import PatternSet
from orbcatch.fitted_q.trees import TreeFQIAgent
from orbcatch.registry import load_agent
from orbcatch.training import train

TINY = ["agent=fqi_trees", "env=cartpole", "total_steps=300", "eval.every_steps=150", "eval.episodes=2",
        "agent.trees.n_trees=5", "checkpoint.every_steps=0", "progress=false", "eval.video=false", "torch_threads=1"]


def chain() -> PatternSet:
    """States 0 -> 1 -> 2 (terminal). Action 0 moves on with reward 0 (1 at the end); action 1
    stays put with reward 0.5 -- every (s, a) once, so a fit with n_min = 2 is exact."""
    d = PatternSet((1,), np.float32)
    s = [np.array([x], np.float32) for x in (0.0, 1.0, 2.0)]
    d.add(s[0], 1, 0.5, s[0], terminated=False, episode_end=True)
    d.add(s[1], 1, 0.5, s[1], terminated=False, episode_end=True)
    d.add(s[0], 0, 0.0, s[1], terminated=False, episode_end=False)
    d.add(s[1], 0, 1.0, s[2], terminated=True, episode_end=True)
    return d


def test_each_iteration_regresses_the_bellman_targets_of_the_previous_q():
    agent, d, gamma = TreeFQIAgent(2, gamma=0.5, n_trees=10, seed=0), chain(), 0.5
    states = np.array([[0.0], [1.0]], np.float32)
    assert agent.q_values(states).tolist() == [[0.0, 0.0], [0.0, 0.0]]  # Q_0 = 0
    agent.fit(d)  # Q_1 = r
    assert agent.q_values(states) == pytest.approx(np.array([[0.0, 0.5], [1.0, 0.5]]))
    agent.fit(d)  # Q_2(s, a) = r + gamma max_b Q_1(s', b), 0 after termination
    expected = np.array([[0.0 + gamma * 1.0, 0.5 + gamma * 0.5], [1.0, 0.5 + gamma * 1.0]])
    assert agent.q_values(states) == pytest.approx(expected)
    assert agent.act(states, 0.0).tolist() == [1, 0] and agent.iterations == 2


def test_cost_formulation_charges_the_terminal_cost_and_acts_on_the_smallest():
    agent = TreeFQIAgent(2, gamma=0.5, n_trees=10, cost=(0.1, 1.0), seed=0)
    agent.fit(chain())  # Q_1 = c_step, or c_term where the transition terminated
    q = agent.q_values(np.array([[0.0], [1.0]], np.float32))
    assert q == pytest.approx(np.array([[0.1, 0.1], [1.0, 0.1]]))
    assert agent.act(np.array([[1.0]], np.float32), 0.0).tolist() == [1]


def test_the_tree_by_tree_mean_is_the_forests_prediction():
    agent = TreeFQIAgent(2, n_trees=7, seed=0)
    agent.fit(chain())
    x = np.random.default_rng(0).uniform(-1, 3, (50, 1)).astype(np.float32)
    assert agent.q_values(x)[:, 0] == pytest.approx(agent.forests[0].predict(x), abs=1e-12)


def test_state_dict_round_trip_keeps_the_ensembles():
    agent = TreeFQIAgent(2, n_trees=5, seed=0)
    agent.fit(chain())
    other = TreeFQIAgent(2, n_trees=5, seed=1)
    other.load_state_dict(agent.state_dict())
    x = np.linspace(0, 2, 7, dtype=np.float32)[:, None]
    assert np.array_equal(other.q_values(x), agent.q_values(x)) and other.iterations == 1


def test_tiny_run_writes_the_standard_run_directory(tmp_path, compose_cfg):
    score = train(compose_cfg(TINY, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"] and result["env_steps"] == 300
    sizes = [f["patterns"] for f in result["fit_log"]]
    assert sizes == sorted(sizes) and sizes[-1] == 300 and result["iterations"] == len(sizes) >= 5
    assert list((tmp_path / "tb").glob("events.*"))
    agent, cfg = load_agent(load_checkpoint(tmp_path), torch.device("cpu"))
    assert isinstance(agent, TreeFQIAgent) and cfg.agent.name == "fqi_trees" and agent.iterations == len(sizes)
    assert agent.act(np.zeros((3, 4), np.float32), 0.0).shape == (3,)


@pytest.mark.parametrize("override, match", [
    ("env=level1", r"agent.regressor = 'extra_trees' needs state vectors, not observations of shape \(4, 64, 64\)"),
    ("agent.trees.n_trees=0", "agent.trees.n_trees = 0 is out of range; allowed: an integer >= 1"),
    ("agent.trees.max_features=1.5", r"agent.trees.max_features = 1.5 is out of range; allowed: in \(0, 1\]"),
    ("agent.regressor=forest", r"agent.regressor = 'forest' is unknown; allowed: \['network', 'extra_trees'\]"),
])
def test_bad_settings_stop_with_one_line_before_training(tmp_path, override, match, compose_cfg):
    overrides = [o for o in TINY if not (override.startswith("env=") and o == "env=cartpole")] + [override]
    with pytest.raises(ConfigError, match=match):
        train(compose_cfg(overrides, tmp_path))
    assert not (tmp_path / "eval.json").exists() and not (tmp_path / "checkpoints").exists()
