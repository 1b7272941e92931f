"""Inverse RL through train(cfg): the run directory, and bad input refused in one line before any work."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orbcatch.errors import ConfigError
from orbcatch.irl import demonstrations as demo_io
from orbcatch.training import train

BASE = ["env=irl_gridworld_4x3", "eval.episodes=5", "progress=false"]


@pytest.mark.parametrize("agent, extra", [("irl_lp", []), ("irl_projection", []),
                                          ("irl_maxent", ["agent.iterations=20", "agent.horizon=30"])])
def test_every_irl_method_writes_a_run_directory(agent, extra, tmp_path, compose_cfg, tensorboard):
    score = train(compose_cfg(BASE + [f"agent={agent}", "env.demonstrations=10"] + extra, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"] and result["demonstrations"] == 10 and result["episodes"] == 5
    assert result["expert_value"] == pytest.approx(0.7803, abs=1e-3)  # the slide's V(START) = 0.78
    assert len(result["reward"]) == 12 and -1e9 < result["value_fraction"] <= 1.0 + 1e-9
    assert (tmp_path / "reward.png").stat().st_size > 5000
    assert "eval/value_fraction" in tensorboard(tmp_path).Tags()["scalars"]


def test_lp_irl_from_20_demonstrations_matches_the_expert(tmp_path, compose_cfg):
    train(compose_cfg(BASE + ["agent=irl_lp"], tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert result["value_fraction"] == pytest.approx(1.0, abs=1e-6)


def refused(compose_cfg, tmp_path, overrides, match):
    run = tmp_path / "run"
    with pytest.raises(ConfigError, match=match) as err:
        train(compose_cfg(BASE + overrides, run))
    assert "\n" not in str(err.value) and not run.exists()


def test_no_demonstrations_is_refused(tmp_path, compose_cfg):
    refused(compose_cfg, tmp_path, ["agent=irl_lp", "env.demonstrations=0"], r"env.demonstrations = 0: .*allowed")
    empty = tmp_path / "empty.npz"
    demo_io.save(demo_io.Demonstrations("gridworld_4x3", 12, 4, []), empty)
    refused(compose_cfg, tmp_path, ["agent=irl_maxent", f"env.demonstrations_file={empty}"], "holds no demonstrations")
    refused(compose_cfg, tmp_path, ["agent=irl_maxent", f"env.demonstrations_file={tmp_path / 'nope.npz'}"],
            "no such file")


def test_demonstrations_from_another_env_are_refused(tmp_path, compose_cfg):
    other = tmp_path / "qlearning.npz"
    demo_io.save(demo_io.Demonstrations("gridworld_qlearning", 16, 4, [(np.array([12, 8, 4]), np.array([0, 0]))]),
                 other)
    refused(compose_cfg, tmp_path, ["agent=irl_projection", f"env.demonstrations_file={other}"],
            r"demonstrations from world 'gridworld_qlearning' \(16 states.*allowed: demonstrations recorded on")


def test_a_saved_file_of_the_same_world_is_used(tmp_path, compose_cfg):
    mine = tmp_path / "mine.npz"
    demos = demo_io.Demonstrations("gridworld_4x3", 12, 4, [(np.array([7, 4, 0, 1, 2, 3, 11]),
                                                                np.array([0, 0, 1, 1, 1, 0]))])
    demo_io.save(demos, mine)
    back = demo_io.load(mine)
    assert [s.tolist() for s, _ in back.trajectories] == [[7, 4, 0, 1, 2, 3, 11]]
    train(compose_cfg(BASE + ["agent=irl_lp", f"env.demonstrations_file={mine}"], tmp_path / "run"))
    assert json.loads((tmp_path / "run" / "eval.json").read_text())["demonstration_steps"] == 6


@pytest.mark.parametrize("overrides, match", [
    (["agent=irl_lp", "agent.name=apprentice"], "agent.name = 'apprentice': allowed IRL methods are lp_irl"),
    (["agent=irl_lp", "agent.gamma=1.0"], "agent.gamma = 1.0: inverse RL here needs 0 < gamma < 1"),
    (["agent=irl_lp", "+agent.lr=0.1"], "agent.lr: not a field of IRL method lp_irl"),
    (["agent=irl_maxent", "agent.horizon=0"], "agent.horizon = 0: must be a positive integer"),
    (["agent=irl_maxent", "agent.causal=maybe"], "agent.causal = 'maybe': allowed values are true, false"),
    (["agent=irl_lp", "env.id=taxi"], "env.id = 'taxi': allowed worlds for inverse RL"),
])
def test_bad_config_is_one_line(overrides, match, tmp_path, compose_cfg):
    refused(compose_cfg, tmp_path, overrides, match)
