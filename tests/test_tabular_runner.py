"""The tabular front door: config files, run_tabular's outputs, and its one-line errors."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from orbcatch.config.compose import compose_config
from orbcatch.errors import ConfigError
from orbcatch.tabular.runner import run_tabular

CONF = Path(__file__).resolve().parents[1] / "conf"
AGENTS = sorted(p.stem for p in (CONF / "agent").glob("*.yaml")
                if OmegaConf.load(p).get("family") == "tabular")
WORLDS = sorted(p.stem for p in (CONF / "env").glob("*.yaml") if OmegaConf.load(p).get("family") == "tabular")
QUICK = {"episodes": 30}  # keep the learners short in tests


def make_cfg(agent: str, env: str, seed: int = 0, **agent_overrides) -> OmegaConf:
    agent_cfg = OmegaConf.load(CONF / "agent" / f"{agent}.yaml")
    env_cfg = OmegaConf.load(CONF / "env" / f"{env}.yaml")
    for key, value in agent_overrides.items():
        agent_cfg[key] = value
    return OmegaConf.create({"seed": seed, "agent": agent_cfg, "env": env_cfg, "eval": {"episodes": 10}})


def test_every_tabular_config_is_found():
    assert {"value_iteration", "policy_iteration", "policy_evaluation", "async_value_iteration", "q_learning",
            "sarsa", "td0", "td_lambda", "monte_carlo", "certainty_equivalence", "experience_replay"} <= set(AGENTS)
    assert {"gridworld_4x3", "gridworld_4x4", "gridworld_qlearning", "gridworld_large", "cliff_walking",
            "frozen_lake"} <= set(WORLDS)


@pytest.mark.parametrize("agent", AGENTS)
def test_every_agent_runs_on_the_4x3_world(agent, tmp_path):
    cfg = make_cfg(agent, "gridworld_4x3")
    if "episodes" in cfg.agent:
        cfg.agent.episodes = QUICK["episodes"]
    result = run_tabular(cfg, tmp_path)
    on_disk = json.loads((tmp_path / "eval.json").read_text())
    assert on_disk["return_mean"] == pytest.approx(result["return_mean"])
    for key in ("episodes", "return_mean", "return_std", "env_steps", "wall_seconds", "sps", "iterations", "values"):
        assert key in on_disk, key
    assert len(on_disk["values"]) == 3 and len(on_disk["values"][0]) == 4 and on_disk["values"][1][1] is None
    assert (tmp_path / "values.png").stat().st_size > 1000
    assert list((tmp_path / "tb").glob("events.out.tfevents.*"))
    if "episodes" in cfg.agent:
        assert on_disk["env_steps"] > 0 and on_disk["iterations"] == QUICK["episodes"]


@pytest.mark.parametrize("world", WORLDS)
def test_every_world_runs_with_value_iteration(world, tmp_path):
    cfg = make_cfg("value_iteration", world, gamma=0.9)
    if world == "gridworld_large":
        cfg.env.rows = cfg.env.cols = 20
    result = run_tabular(cfg, tmp_path)
    assert result["iterations"] > 0 and result["episodes"] == 10


def test_front_door_prints_the_slide_table(tmp_path, capsys):
    """``train.py agent=value_iteration env=gridworld_4x3 env.slip=0.2 agent.gamma=0.99``."""
    cfg = make_cfg("value_iteration", "gridworld_4x3", gamma=0.99)
    cfg.env.slip = 0.2
    result = run_tabular(cfg, tmp_path)
    out = capsys.readouterr().out
    assert "0.86 →    0.90 →    0.93 →      +1" in out
    assert "0.78 ↑    0.75 ←    0.71 ←    0.49 ←" in out
    assert [round(v, 2) for v in result["values"][2]] == [0.78, 0.75, 0.71, 0.49]
    assert result["policy"][2] == ["↑", "←", "←", "←"]


def test_tensorboard_curves(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run_tabular(make_cfg("q_learning", "gridworld_qlearning", gamma=0.9, episodes=20), tmp_path / "q")
    run_tabular(make_cfg("value_iteration", "gridworld_4x3"), tmp_path / "vi")
    q = EventAccumulator(str(tmp_path / "q" / "tb")).Reload()
    assert len(q.Scalars("charts/episodic_return")) == 20
    vi = EventAccumulator(str(tmp_path / "vi" / "tb")).Reload()
    deltas = [e.value for e in vi.Scalars("charts/delta")]
    assert deltas[-1] < 1e-6 <= deltas[-2]
    assert "eval/values" in vi.Tags()["images"]


def test_same_seed_same_result(tmp_path):
    a = run_tabular(make_cfg("sarsa", "gridworld_4x3", episodes=40), tmp_path / "a")
    b = run_tabular(make_cfg("sarsa", "gridworld_4x3", episodes=40), tmp_path / "b")
    assert a["values"] == b["values"] and a["return_mean"] == b["return_mean"]


@pytest.mark.parametrize("field, value, message", [
    ("agent.name", "value_iterations", r"agent.name = 'value_iterations': allowed tabular agents are value_iteration"),
    ("env.name", "gridworld_5x5", r"env.name = 'gridworld_5x5': allowed tabular worlds are gridworld_4x4"),
    ("env.slip", 1.5, r"env.slip = 1.5: must lie in \[0.0, 1.0\]"),
    ("agent.gamma", 1.2, r"agent.gamma = 1.2: must lie in \[0.0, 1.0\]"),
    ("agent.theta", 0.0, r"agent.theta = 0.0: must lie in \(0.0, inf\)"),
    ("agent.form", "fast", r"agent.form = 'fast': allowed values are readable, vectorised"),
    ("env.slipp", 0.1, r"env.slipp: not a field of world gridworld_4x3; allowed fields: slip, step_reward, max_steps"),
])
def test_bad_config_fails_with_one_clear_line(field, value, message, tmp_path):
    cfg = make_cfg("value_iteration", "gridworld_4x3")
    OmegaConf.update(cfg, field, value, force_add=True)
    with pytest.raises(ConfigError, match=message):  # train.py prints it as one line (exit 2)
        run_tabular(cfg, tmp_path)
    assert not (tmp_path / "eval.json").exists()


def test_explicit_world_and_a_bad_p_matrix(tmp_path):
    """A two-state MDP written in the config; a row of P that does not sum to 1 is named."""
    good = {"family": "tabular", "name": "explicit", "P": [[[0.0, 1.0]], [[0.0, 1.0]]], "R": [1.0, 0.0],
            "terminal": [False, True]}
    cfg = OmegaConf.create({"seed": 0, "agent": OmegaConf.load(CONF / "agent" / "value_iteration.yaml"),
                            "env": good, "eval": {"episodes": 2}})
    assert run_tabular(cfg, tmp_path / "good")["return_mean"] == 1.0
    cfg.env.P = [[[0.5, 0.4]], [[0.0, 1.0]]]
    with pytest.raises(ConfigError, match=r"P\[s=0, a=0, :\] sums to 0.9; every row of P must sum to 1"):
        run_tabular(cfg, tmp_path / "bad")


def test_hydra_compose_with_the_slide_overrides(tmp_path):
    """The config groups compose under Hydra with the issue's command-line overrides."""
    shutil.copytree(CONF / "agent", tmp_path / "agent")
    shutil.copytree(CONF / "env", tmp_path / "env")
    (tmp_path / "config.yaml").write_text("defaults:\n  - agent: value_iteration\n  - env: gridworld_4x3\n"
                                          "  - _self_\nseed: 0\n")
    cfg = compose_config(["env.slip=0.01", "agent.gamma=0.99"], conf_dir=tmp_path)
    result = run_tabular(cfg, tmp_path / "run")
    assert [round(v, 2) for v in result["values"][2]] == [0.85, 0.87, 0.90, 0.86]
