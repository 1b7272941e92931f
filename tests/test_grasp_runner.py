"""The grasp learners' front door: train(cfg) writes the run directory; bad input is one line, no files."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf, open_dict

from orbcatch.errors import ConfigError
from orbcatch.grasping.env import GraspEnv
from orbcatch.grasping.search import learn_grasps
from orbcatch.grasping.td_control import TDLambdaControl
from orbcatch.training import train

QUICK = ["progress=false", "torch_threads=1", "eval.episodes=3"]
SMALL = ["env.n_xy=2", "env.n_theta=6"]


def test_grasp_search_writes_a_complete_run_directory(tmp_path, compose_cfg, tensorboard):
    cfg = compose_cfg(["env=grasp_mug", "agent=grasp_search", "agent.episodes=40", *SMALL, *QUICK], tmp_path)
    score = train(cfg)
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"]
    assert result["train_episodes"] == 40 and 0 < result["grasp_trials"] <= 40
    assert result["grasps_found"] >= 1 and result["best_quality"] > 0
    assert result["compare"]["trials"] == result["grasp_trials"]  # brute force gets as many trials
    assert result["table_size"] > 0 and result["removed_by_cutoff"] > 0
    assert (tmp_path / "search.png").stat().st_size > 5000 and (tmp_path / "grasps.gif").stat().st_size > 1000
    tags = tensorboard(tmp_path).Tags()["scalars"]
    assert {"charts/grasps_found", "charts/table_size", "charts/episodic_return", "eval/return_mean"} <= set(tags)


def test_same_seed_same_search():
    def search(seed: int):
        env = GraspEnv("telephone", n_xy=2, n_theta=6)
        learner = TDLambdaControl(env.action_space.n, cutoff_actions=(env.actions.index("grasp"),))
        log = learn_grasps(env, learner, 40, np.random.default_rng(seed), seed=seed)
        return log.found, log.trials, log.table_size, log.returns, log.grasps

    assert search(3) == search(3)
    assert search(3) != search(4)


@pytest.fixture(scope="module")
def base_cfg(compose_cfg):
    return compose_cfg(["env=grasp_mug", "agent=grasp_search", *QUICK])


@pytest.mark.parametrize(("override", "message"), [
    ("env.object=spoon", "env.object = 'spoon': allowed values are box, bar, L, disc, mug, telephone"),
    ("agent.beta=1.5", "agent.beta = 1.5: must lie in [0.0, 1.0]"),
    ("agent.beta=-0.1", "agent.beta = -0.1: must lie in [0.0, 1.0]"),
    ("agent.lambda_=1.2", "agent.lambda_ = 1.2: must lie in [0.0, 1.0]"),
    ("agent.lambda_=-0.5", "agent.lambda_ = -0.5: must lie in [0.0, 1.0]"),
    ("env.opening=40", "wider than the table (env.table_size = 60.0)"),
    ("env.table_size=15", "wider than the table (env.table_size = 15"),
    ("agent.method=q", "agent.method = 'q': allowed values are sarsa, watkins"),
    ("agent.betta=0.9", "agent.betta: not a field of grasp_search"),
    ("env.obs_type=pixels", "env.obs_type = 'pixels': the grasp learners read the pose grid"),
    ("agent.name=grasp_dance", "agent.name = 'grasp_dance': allowed grasp experiments are grasp_search"),
])
def test_bad_input_is_one_line_before_any_work(override, message, tmp_path, base_cfg):
    run_dir = tmp_path / "run"
    cfg = copy.deepcopy(base_cfg)
    key, value = override.split("=")
    with open_dict(cfg):
        OmegaConf.update(cfg, key, yaml.safe_load(value), force_add=True)
        cfg.run_dir = str(run_dir)
    with pytest.raises(ConfigError) as err:
        train(cfg)
    assert message in str(err.value) and "\n" not in str(err.value)
    assert not run_dir.exists()  # refused before the run directory was made
