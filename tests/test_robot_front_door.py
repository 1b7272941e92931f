"""``train.py env=robot_* agent=robot_*``: the run directory, and bad input in one line before any work."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from orbcatch.errors import ConfigError
from orbcatch.robots.gait import check_gait
from orbcatch.training import train

CONF = Path(__file__).resolve().parents[1] / "conf"
GAIT = ["env=robot_quadruped", "agent=robot_kohl_stone", "agent.budget=45", "eval.episodes=2", "env.duration=1.5"]
HOVER = ["env=robot_helicopter", "agent=robot_pegasus_hover", "env.pilot_seconds=20", "env.horizon=30",
         "agent.budget=6", "agent.scenarios=2", "eval.episodes=1", "eval.video=false"]
CRAWLER = ["env=robot_crawler", "agent=robot_crawler_q_learning", "agent.episodes=3", "agent.episode_moves=20",
           "agent.eval_moves=8", "eval.episodes=1"]
CAR = ["env=robot_car", "agent=robot_pegasus_steering", "agent.budget=3", "agent.scenarios=2", "agent.views=50",
       "env.seconds=2.0", "eval.episodes=2"]


def test_every_robot_config_composes(compose_cfg):
    for agent in sorted(p.stem for p in (CONF / "agent").glob("robot_*.yaml")):
        assert compose_cfg([f"agent={agent}"]).agent.family == "orbcatch.robots.spec.SPEC"
    for env in sorted(p.stem for p in (CONF / "env").glob("robot_*.yaml")):
        cfg = compose_cfg([f"env={env}"])
        assert cfg.env.family == "robots" and cfg.env.id.startswith("orbcatch/Robot")


def test_gait_search_writes_a_run_directory(tmp_path, compose_cfg, scalars):
    score = train(compose_cfg(GAIT, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"] and result["evaluations"] == 45 and result["episodes"] == 2
    assert result["return_mean"] > result["start_speed_mean"] > 0.1  # one iteration already helps
    assert len(result["gait"]) == 12 and result["env_steps"] == 45 * 75
    assert (tmp_path / "search.png").stat().st_size > 1000 and (tmp_path / "gait.gif").stat().st_size > 1000
    assert [step for step, _ in scalars(tmp_path, "charts/estimated_speed")] == [45]


def test_hover_pipeline_writes_a_run_directory(tmp_path, compose_cfg):
    train(compose_cfg(HOVER, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert set(result["flights"]) == {"controller", "pilot", "pilot_without_noise"}
    assert result["evaluations"] == 6 and result["pilot_data_steps"] == 1000
    assert result["model"]["one_step_rmse_lwlr"] > 0 and (tmp_path / "hover.png").is_file()
    assert list((tmp_path / "tb").glob("events.out.tfevents.*"))


def test_crawler_writes_a_run_directory(tmp_path, compose_cfg):
    train(compose_cfg(CRAWLER, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert {"return_mean", "hand_written_gait", "episodes"} <= set(result)
    assert (tmp_path / "crawler.gif").is_file()


def test_obstacle_avoidance_writes_a_run_directory(tmp_path, compose_cfg):
    train(compose_cfg(CAR, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert set(result["runs"]) == {"found", "hand_written"} and len(result["policy"]) == 6
    assert 0 <= result["return_mean"] <= 10.0 and (tmp_path / "car.png").is_file()


BAD = [
    (GAIT + ["env.start_gait=[0.04,0,0,0.04,0,0.5,0.06,0,0.3,0.3,5.0,0.6]"],
     "env.start_gait.period = 5.0 is out of its physical range; allowed: [0.25, 1]"),
    (GAIT + ["env.start_gait=[0.04,0,0,0.04,0,0.5,0.06,0,0.3,0.3,0.5]"], "env.start_gait has 11 values"),
    (GAIT + ["agent.eps=-0.1"], "agent.eps = -0.1 is out of range; allowed: a number > 0"),
    (GAIT + ["agent.eta=-2"], "agent.eta = -2 is out of range; allowed: a number > 0"),
    (GAIT + ["agent.eta=0"], "agent.eta = 0 is out of range"),
    (GAIT + ["agent.t=0"], "agent.t = 0 is out of range; allowed: an integer >= 1"),
    (GAIT + ["agent.budget=10"], "agent.budget = 10 is less than one iteration (45 evaluations)"),
    (GAIT + ["+agent.lr=0.1"], "agent.lr: not a field of agent=kohl_stone; allowed fields: budget, eps, eta, t"),
    (["env=robot_helicopter", "agent=robot_kohl_stone"], "agent.name = 'kohl_stone' does not run on env=helicopter"),
    (HOVER + ["agent.scenarios=0"], "agent.scenarios = 0 is out of range; allowed: an integer >= 1"),
    (HOVER + ["agent.noise=sometimes"], "agent.noise = 'sometimes'; allowed: pegasus, fresh"),
    (HOVER + ["agent.optimiser=newton"], "agent.optimiser = 'newton'; allowed: finite_difference, hill_climbing"),
    (HOVER + ["agent.sigma=-1"], "agent.sigma = -1 is out of range"),
    (CRAWLER + ["agent.alpha=1.5"], "agent.alpha = 1.5 is out of range"),
    (CRAWLER + ["env.n_angles=1"], "env.n_angles = 1 is out of range"),
    (CAR + ["agent.scenarios=0"], "agent.scenarios = 0 is out of range; allowed: an integer >= 1"),
    (CAR + ["env.density=-1"], "env.density = -1 is out of range"),
]


@pytest.mark.parametrize("overrides, message", BAD, ids=[b[1].split(" ")[0] + f"-{i}" for i, b in enumerate(BAD)])
def test_bad_input_is_one_line_before_any_work(overrides, message, tmp_path, compose_cfg):
    run_dir = tmp_path / "run"
    with pytest.raises(ConfigError) as err:
        train(compose_cfg(overrides, run_dir))
    assert message in str(err.value) and "\n" not in str(err.value)
    assert not run_dir.exists()


def test_check_gait_names_the_parameter():
    with pytest.raises(ConfigError, match=r"^gait.front_height = -0.01 is out of its physical range; "
                                          r"allowed: \[0, 0.1\]$"):
        check_gait([-0.01] + [0.0] * 11)
