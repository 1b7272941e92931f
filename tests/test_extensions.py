"""The assignment's plug-ins from files outside the package: each used by train(cfg), each broken one refused."""

from __future__ import annotations

import functools
import json

import numpy as np
import pytest

from examples.student.exploration import Boltzmann
from examples.student.reward import closer_to_the_orb, target_orb_x
from orbcatch.envs.preprocessing import make_env
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.plugins import LinearEpsilonGreedy, PluginError
from orbcatch.training import train

BUDGET = ["total_steps=300", "agent.learning_starts=100", "agent.buffer_size=500", "eval.every_steps=0",
          "eval.episodes=1", "eval.video=false", "checkpoint.every_steps=0", "progress=false", "torch_threads=1",
          "env.max_episode_steps=100"]
STATE_LEVEL1 = ["env=level1", "env.kwargs.obs_type=state", "model=mlp", "preprocess=none", "reward=sparse"]
PIXELS_42 = ["env=level1", "env.kwargs.obs_size=[42,42]", "preprocess=gray64_stack4", "preprocess.resize=null"]
CARTPOLE = ["experiment=cartpole_dqn", "agent.train_freq=4", "agent.gradient_steps=1", *BUDGET]


# --- 1. reward function ------------------------------------------------------------------
def test_the_reward_function_gets_the_transition_and_its_value_is_the_reward():
    fn = functools.partial(closer_to_the_orb, weight=0.5)
    env = make_env("orbcatch/OrbCatch-v0", {"level": 1, "obs_type": "state"}, reward_fn=fn)
    env.reset(seed=0)
    seen = 0
    for action in [2] * 30:
        state, reward, _, _, info = env.step(action)
        x_orb = target_orb_x(state)
        expected = info["score"] + (0.0 if x_orb is None else 0.5 * (1 - abs(state[0] - x_orb) / 2))
        assert reward == pytest.approx(expected, abs=1e-6)
        seen += x_orb is not None
    assert seen >= 20  # the orb is in the air on most steps, so the bonus is really paid


def test_a_students_reward_is_what_the_agent_learns_from(tmp_path, compose_cfg, scalars):
    train(compose_cfg(STATE_LEVEL1 + BUDGET + ["reward.fn._target_=examples.student.reward.closer_to_the_orb"],
                      tmp_path))
    returns = dict(scalars(tmp_path, "charts/episodic_return"))
    scores, lengths = dict(scalars(tmp_path, "charts/episodic_game_score")), dict(scalars(tmp_path, "charts/episodic_length"))
    assert len(returns) >= 2
    for step, ret in returns.items():  # return = game score + a bonus in (0, 0.1] per step
        assert 0.02 * lengths[step] < ret - scores[step] <= 0.1 * lengths[step] + 1e-4


# --- 2. preprocessing wrapper -------------------------------------------------------------
def test_a_students_wrapper_changes_what_the_network_sees(tmp_path, compose_cfg, tensorboard):
    overrides = PIXELS_42 + BUDGET + ["agent.train_freq=1", "agent.batch_size=16",
                                      "preprocess.wrappers.student._target_=examples.student.wrapper.MotionChannel"]
    train(compose_cfg(overrides, tmp_path))
    weights = load_checkpoint(tmp_path)["agent"]["q_network"]
    assert weights["torso.0.weight"].shape == (16, 5, 8, 8)  # 4 stacked frames + the motion channel
    import imageio.v2 as imageio

    grid = imageio.imread(tmp_path / "frame_stack.png")
    assert grid.shape == (42, 5 * 42 + 4 * 2)  # five panels, 2-pixel gaps
    acc = tensorboard(tmp_path)
    assert {"hist/q_values", "hist/td_errors", "hist/grad_norms"} <= set(acc.Tags()["histograms"])
    assert "debug/frame_stack" in acc.Tags()["images"]
    q = acc.Histograms("hist/q_values")[0].histogram_value
    assert q.num == 16 * 3  # Q(s, a) of the 3 actions over the replay sample of 16


# --- 3. Q-network -------------------------------------------------------------------------
def test_a_students_network_is_the_one_trained(tmp_path, compose_cfg):
    train(compose_cfg(CARTPOLE + ["model._target_=examples.student.network.TinyQNetwork"], tmp_path))
    weights = load_checkpoint(tmp_path)["agent"]["q_network"]
    assert sorted(weights) == ["q.0.bias", "q.0.weight", "q.2.bias", "q.2.weight"]
    assert sum(w.numel() for w in weights.values()) == 4 * 64 + 64 + 64 * 2 + 2  # 450, not the MLP's 67k


# --- 4. exploration policy ---------------------------------------------------------------
def test_the_default_epsilon_greedy_as_a_plugin_reproduces_the_builtin_run(tmp_path, compose_cfg):
    train(compose_cfg(CARTPOLE, tmp_path / "builtin"))
    train(compose_cfg(CARTPOLE + ["exploration=linear_epsilon_greedy"], tmp_path / "plugin"))
    a, b = (load_checkpoint(tmp_path / name)["agent"] for name in ("builtin", "plugin"))
    assert a["updates"] == b["updates"] == 50
    for key, value in a["q_network"].items():
        assert value.equal(b["q_network"][key])
    assert (json.loads((tmp_path / "builtin" / "eval.json").read_text())["scores"]
            == json.loads((tmp_path / "plugin" / "eval.json").read_text())["scores"])


def test_a_students_boltzmann_policy_drives_the_actions(tmp_path, compose_cfg, scalars):
    hot = ["exploration=boltzmann", "exploration.temperature=1000", "exploration.final_temperature=1000"]
    train(compose_cfg(CARTPOLE + hot, tmp_path))
    epsilons = [v for _, v in scalars(tmp_path, "charts/epsilon")]
    # T = 1000 >> |Q|: pi is uniform over CartPole's 2 actions, 1 - max_a pi = 0.5 (epsilon-greedy: 1.0)
    assert epsilons and all(0.49 < e <= 0.5 for e in epsilons)


def test_boltzmann_and_epsilon_greedy_sample_the_right_frequencies():
    q = np.array([[0.0, np.log(3.0)]] * 20000, dtype=np.float32)  # softmax at T = 1: (0.25, 0.75)
    actions = Boltzmann(1.0, 1.0)(q, 0, np.random.default_rng(0))
    assert actions.mean() == pytest.approx(0.75, abs=0.01)
    greedy = LinearEpsilonGreedy(1.0, 0.2, 0.5, 100)
    actions = greedy(q, 50, np.random.default_rng(0))  # epsilon = 0.2: 0.9 pick the greedy action 1
    assert greedy.epsilon == pytest.approx(0.2) and actions.mean() == pytest.approx(0.9, abs=0.01)


# --- broken plug-ins: refused with one line before training (orbcatch.plugins.PluginError) ---
BROKEN = "tests.plugins.student_broken"


@pytest.mark.parametrize("overrides, match", [
    ([f"reward.fn._target_={BROKEN}.reward_as_tuple"], f"reward.fn {BROKEN}.reward_as_tuple returned tuple"),
    ([f"reward.fn._target_={BROKEN}.reward_nan"], "returned nan; allowed: a finite float"),
    (["reward.fn._target_=my_reward.nope"], "reward.fn._target_ = 'my_reward.nope' cannot be imported"),
    ([f"preprocess.wrappers.student._target_={BROKEN}.ResizeWithoutSpace"],
     r"gave an observation of shape \(42, 21, 2\) uint8 but observation_space is \(42, 42, 3\)"),
    ([f"preprocess.wrappers.student._target_={BROKEN}.not_a_wrapper"], "returned Box; allowed: a gymnasium.Env"),
    ([f"model._target_={BROKEN}.WrongActionsQNetwork"],
     r"returned shape \(2, 4\) for a batch of 2 observations; allowed: \(batch, n_actions\) = \(2, 3\)"),
    ([f"model._target_={BROKEN}.SqueezedQNetwork"], r"returned shape \(2,\) for a batch of 2"),
    ([f"model._target_={BROKEN}.NumpyQNetwork"], "returned Q-values without a gradient"),
    (["model._target_=torch.nn.Linear"], "model torch.nn.Linear could not be built with obs_shape.*"
                                          "TypeError: Linear.__init__.. got an unexpected keyword argument 'dueling'"),
    (["model=se_small_cnn", "model.reduction=0"], r"\(ValueError: model.reduction = 0; allowed: an integer >= 1\)"),
    (["model=relational_small_cnn", "model.heads=3"],
     r"\(ValueError: model.heads = 3 does not divide model.dim = 64; allowed: a divisor of model.dim\)"),
    ([f"exploration._target_={BROKEN}.float_actions"], "returned dtype float64; allowed: integer actions"),
    ([f"exploration._target_={BROKEN}.one_action_too_many"], r"returned actions \[3\]; allowed: 0..2"),
    ([f"exploration._target_={BROKEN}.scalar_action"], r"returned shape \(\) for 1 env\(s\)"),
])
def test_a_broken_plugin_is_refused_before_training(tmp_path, overrides, match, compose_cfg):
    base = ["env=level1", "env.kwargs.obs_size=[42,42]", "preprocess=none", *BUDGET]
    with pytest.raises(PluginError, match=match) as err:
        train(compose_cfg(base + overrides, tmp_path))
    assert "\n" not in str(err.value)
    assert not (tmp_path / "checkpoints").exists() and not (tmp_path / "eval.json").exists()
