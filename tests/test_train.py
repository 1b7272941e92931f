"""train(cfg) end to end: every config group composes, tiny runs, resume, determinism, bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from hydra.errors import MissingConfigException
from omegaconf import OmegaConf

from orbcatch.config.build import env_factory, env_kwargs, q_network
from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import CheckpointError, load_checkpoint
from orbcatch.experiment.context import TrainingDiverged
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("model", options("model"))
def test_every_model_composes_and_instantiates(model, compose_cfg):
    env = "env=cartpole" if "mlp" in model else "env=level1"
    cfg = compose_cfg([env, f"model={model}"])
    net = q_network(cfg, (4,) if "mlp" in model else (4, 84, 84), 3)
    assert sum(p.numel() for p in net.parameters()) > 1000


@pytest.mark.parametrize("env", [e for e in options("env") if e.startswith("level") or e == "cartpole"])
@pytest.mark.parametrize("preprocess", options("preprocess"))
def test_every_env_and_preprocess_builds(env, preprocess, compose_cfg):
    cfg = compose_cfg([f"env={env}", f"preprocess={preprocess}"])
    e = env_factory(cfg)()
    obs, _ = e.reset(seed=0)
    assert e.observation_space.contains(obs)


@pytest.mark.parametrize("reward", options("reward"))
def test_every_reward_composes(reward, compose_cfg):
    cfg = compose_cfg([f"reward={reward}"])
    kwargs = env_kwargs(cfg)
    assert set(kwargs["shaping"]) == set(cfg.reward.terms)


@pytest.mark.parametrize("agent", options("agent"))
def test_every_agent_composes(agent, compose_cfg):
    cfg = compose_cfg([f"agent={agent}"])
    assert cfg.agent.family in ("online", "tabular", "nfq", "sb3") or cfg.agent.family.startswith("orbcatch.")


def test_unknown_group_value_is_refused(compose_cfg):
    with pytest.raises(MissingConfigException, match="Could not find 'env/level9'"):
        compose_cfg(["env=level9"])


def test_tiny_run_writes_a_complete_run_directory(tmp_path, compose_cfg, tiny_cartpole, tensorboard):
    score = train(compose_cfg(tiny_cartpole + ["eval.video=true"], tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert score == result["return_mean"]
    for key in ("episodes", "return_mean", "return_std", "env_steps", "wall_seconds", "sps"):
        assert key in result
    assert result["env_steps"] == 600 and result["episodes"] == 2 and result["sps"] > 0
    assert [h["step"] for h in result["history"]] == [300, 600]
    assert (tmp_path / "checkpoints" / "last.pt").is_file() and (tmp_path / "checkpoints" / "best.pt").is_file()
    assert (tmp_path / "eval.gif").stat().st_size > 1000
    events = list((tmp_path / "tb").glob("events.out.tfevents.*"))
    assert events
    tags = tensorboard(tmp_path).Tags()
    assert {"charts/episodic_game_score", "charts/episodic_length", "losses/td_loss", "eval/return_mean"} <= set(tags["scalars"])
    assert "eval/video" in tags["images"]


def test_resume_continues_the_same_run(tmp_path, compose_cfg, tiny_cartpole):
    train(compose_cfg(tiny_cartpole, tmp_path))
    first = load_checkpoint(tmp_path)
    assert first["global_step"] == 600
    train(compose_cfg(tiny_cartpole + [f"resume={tmp_path}", "total_steps=900"]))
    resumed = load_checkpoint(tmp_path)
    assert resumed["global_step"] == 900
    assert resumed["agent"]["updates"] > first["agent"]["updates"]
    result = json.loads((tmp_path / "eval.json").read_text())
    assert result["env_steps"] == 900 and result["history"][0]["step"] == 300


def test_two_runs_with_the_same_seed_are_identical(tmp_path, compose_cfg, tiny_cartpole):
    results = []
    for name in ("a", "b"):
        train(compose_cfg(tiny_cartpole, tmp_path / name))
        state = load_checkpoint(tmp_path / name)
        results.append((json.loads((tmp_path / name / "eval.json").read_text())["scores"],
                        state["agent"]["q_network"]))
    assert results[0][0] == results[1][0]
    for key, value in results[0][1].items():
        assert value.equal(results[1][1][key])


@pytest.mark.parametrize("agent", ["dqn", "sb3_dqn"])
def test_evaluating_more_often_leaves_training_unchanged(tmp_path, agent, compose_cfg, tiny_cartpole):
    """The evaluation draws from its own generator (also with eval.epsilon > 0): the weights
    after 600 steps are the same whether the run was evaluated 2 or 6 times."""
    weights = []
    for name, every in (("few", 300), ("many", 100)):
        train(compose_cfg([*tiny_cartpole, f"agent={agent}", f"eval.every_steps={every}", "eval.epsilon=0.1"],
                          tmp_path / name))
        state = load_checkpoint(tmp_path / name)["agent"]
        weights.append(state.get("q_network", state.get("policy")))
        assert len(json.loads((tmp_path / name / "eval.json").read_text())["history"]) == 600 // every
    assert weights[0].keys() == weights[1].keys() and len(weights[0]) >= 4
    for key, value in weights[0].items():
        assert value.equal(weights[1][key]), key


@pytest.mark.parametrize("agent", ["dqn", "sb3_dqn"])
def test_stop_at_threshold_ends_training_at_the_first_evaluation_that_reaches_it(tmp_path, agent, compose_cfg,
                                                                              tiny_cartpole):
    """eval.stop_at_threshold: a threshold every evaluation reaches ends training at the first one
    (300 of 600 steps, one history entry: the final evaluation replaces it); one none reaches
    changes nothing."""
    runs = {}
    for name, threshold in (("reached", -1.0), ("never", 1e9)):
        train(compose_cfg([*tiny_cartpole, f"agent={agent}", "eval.every_steps=200", "eval.stop_at_threshold=true",
                           f"env.threshold={threshold}"], tmp_path / name))
        runs[name] = json.loads((tmp_path / name / "eval.json").read_text())
    reached, never = runs["reached"], runs["never"]
    assert reached["env_steps"] == 200 and reached["steps_to_threshold"] == 200
    assert [h["step"] for h in reached["history"]] == [200]
    assert never["env_steps"] == 600 and never["steps_to_threshold"] is None
    assert [h["step"] for h in never["history"]] == [200, 400, 600]


@pytest.mark.parametrize("override, match", [
    ("agent.lr=-0.001", "agent.lr = -0.001 is out of range; allowed: > 0"),
    ("agent.batch_size=5000", "agent.batch_size = 5000 is larger than agent.buffer_size = 1000"),
    ("agent.gamma=1.5", "agent.gamma = 1.5 is out of range"),
    ("total_steps=0", "total_steps = 0 is out of range"),
    ("device=tpu", "device = 'tpu' is unknown"),
    ("keep_heap=sometimes", "keep_heap = .sometimes. is out of range; allowed: true or false"),
])
def test_bad_values_are_refused_before_training(tmp_path, override, match, compose_cfg, tiny_cartpole):
    with pytest.raises(ConfigError, match=match):
        train(compose_cfg(tiny_cartpole + [override], tmp_path))
    assert not (tmp_path / "eval.json").exists() and not (tmp_path / "checkpoints").exists()


def test_replay_memory_larger_than_ram_is_refused(tmp_path, compose_cfg):
    with pytest.raises(ConfigError, match="needs .* GiB .* allowed: a smaller agent.buffer_size"):
        train(compose_cfg(["env=level1", "agent.buffer_size=100000000", "progress=false"], tmp_path))
    assert not (tmp_path / "checkpoints").exists()


def test_missing_and_corrupt_checkpoints(tmp_path, compose_cfg, tiny_cartpole):
    with pytest.raises(CheckpointError, match="does not exist"):
        train(compose_cfg(tiny_cartpole + [f"resume={tmp_path / 'nope'}"]))
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="corrupt or unreadable"):
        train(compose_cfg(tiny_cartpole + [f"resume={bad}"]))


def test_a_loss_that_explodes_stops_the_run_and_keeps_the_last_good_checkpoint(tmp_path, compose_cfg, tiny_cartpole):
    overrides = tiny_cartpole + ["model._target_=tests.plugins.broken_nets.ExplodingQNetwork",
                                 "agent.learning_starts=400", "checkpoint.every_steps=200", "agent.max_grad_norm=null"]
    with pytest.raises(TrainingDiverged, match="the TD loss became"):
        train(compose_cfg(overrides, tmp_path))
    trusted = ["tests.plugins.broken_nets.ExplodingQNetwork"]  # not orbcatch's: a checkpoint names it
    assert load_checkpoint(tmp_path, trusted=trusted)["global_step"] == 400  # saved before the first update
    assert not (tmp_path / "eval.json").exists()


def run_cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_cli_errors_are_one_line_with_a_nonzero_exit(tmp_path):
    bad = run_cli("train.py", "agent.lr=-1", f"run_dir={tmp_path}", "hydra.run.dir=" + str(tmp_path / "h"))
    assert bad.returncode == 2
    assert bad.stderr.strip() == "error: agent.lr = -1 is out of range; allowed: > 0"
    missing = run_cli("evaluate.py", f"checkpoint={tmp_path / 'none.pt'}", f"out={tmp_path}")
    assert missing.returncode == 2 and missing.stderr.strip().startswith("error: checkpoint")
    assert len(missing.stderr.strip().splitlines()) == 1


def test_evaluate_py_prints_the_table_and_writes_json(tmp_path, compose_cfg, tiny_cartpole):
    train(compose_cfg(tiny_cartpole, tmp_path))
    done = run_cli("evaluate.py", f"checkpoint={tmp_path}", "episodes=3", "video=false")
    assert done.returncode == 0, done.stderr
    assert "| episodes | mean | std | min | max | catch rate |" in done.stdout
    result = json.loads((tmp_path / "eval_best.json").read_text())
    assert result["episodes"] == 3 and len(result["scores"]) == 3


def test_vector_envs_store_final_observations_and_count_steps(tmp_path, compose_cfg, tiny_cartpole):
    train(compose_cfg(tiny_cartpole + ["num_envs=3", "total_steps=900"], tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert result["env_steps"] == 900 and result["episodes_trained"] >= 20


def test_pixel_level1_tiny_run_with_frame_stacks(tmp_path, compose_cfg):
    overrides = ["env=level1", "total_steps=300", "agent.learning_starts=100", "agent.buffer_size=500",
                 "eval.every_steps=0", "eval.episodes=1", "checkpoint.every_steps=0", "progress=false",
                 "torch_threads=1", "env.max_episode_steps=100", "preprocess=gray64_stack4"]
    train(compose_cfg(overrides, tmp_path))
    result = json.loads((tmp_path / "eval.json").read_text())
    assert result["env_steps"] == 300 and 0.0 <= result["catch_rate"] <= 1.0
    assert (tmp_path / "eval.gif").is_file()


def test_curriculum_moves_the_same_agent_up_the_levels(tmp_path, compose_cfg):
    overrides = ["experiment=curriculum", "total_steps=600", "agent.learning_starts=100", "agent.buffer_size=1000",
                 "eval.every_steps=200", "eval.episodes=1", "eval.video=false", "checkpoint.every_steps=0",
                 "progress=false", "torch_threads=1", "env.max_episode_steps=60",
                 "curriculum.promote_at=0.01", "curriculum.levels=[1,3,5]"]
    train(compose_cfg(overrides, tmp_path))
    history = json.loads((tmp_path / "eval.json").read_text())["history"]
    levels = [h.get("level") for h in history[:-1]]
    assert levels[0] in (1, 3) and levels[-1] == 5 or all(h["catch_rate"] < 0.01 for h in history[:-1])
    assert sorted(set(levels)) == sorted(set(levels) & {1, 3, 5})


def test_a_resumed_curriculum_goes_on_at_its_last_level(tmp_path, compose_cfg):
    overrides = ["experiment=curriculum", "agent.learning_starts=100", "agent.buffer_size=1000",
                 "eval.every_steps=200", "eval.episodes=2", "eval.epsilon=1.0", "eval.video=false",
                 "checkpoint.every_steps=200", "progress=false", "torch_threads=1", "env.max_episode_steps=300",
                 "curriculum.promote_at=0.01", "curriculum.levels=[1,3,5]"]
    train(compose_cfg(overrides + ["total_steps=400"], tmp_path))
    first = json.loads((tmp_path / "eval.json").read_text())["history"]
    # each evaluation records the level it ran on; every one caught >= 1%: promoted each time
    assert [h["level"] for h in first] == [1, 3] and all(h["catch_rate"] >= 0.01 for h in first)
    train(compose_cfg(overrides + ["total_steps=600", f"resume={tmp_path}"]))
    history = json.loads((tmp_path / "eval.json").read_text())["history"]
    assert history[:2] == first and history[2]["level"] == 5  # on at level 5, not back at level 1


def test_a_curriculum_can_grow_one_field_of_a_level(tmp_path, compose_cfg, scalars):
    stages = [{"base": 2, "max_orbs": 1}, {"base": 2, "max_orbs": 2}, 2]
    overrides = ["experiment=level2_orbs", "agent.learning_starts=100", "agent.buffer_size=1000", "total_steps=600",
                 "eval.every_steps=200", "eval.episodes=2", "eval.epsilon=1.0", "eval.video=false",
                 "checkpoint.every_steps=0", "progress=false", "torch_threads=1", "env.max_episode_steps=300",
                 "curriculum.promote_at=0.01"]
    cfg = compose_cfg(overrides, tmp_path)
    assert OmegaConf.to_container(cfg.curriculum.levels) == stages
    train(cfg)
    history = json.loads((tmp_path / "eval.json").read_text())["history"]
    # random play (eval epsilon 1) catches >= 1% in 300 steps: promoted after every evaluation
    assert [h["level"] for h in history[:3]] == stages and all(h["catch_rate"] >= 0.01 for h in history[:2])
    stage_log = [v for _, v in scalars(tmp_path, "charts/curriculum_stage")]
    assert stage_log[:2] == [2.0, 3.0] and set(stage_log[2:]) <= {3.0}


def test_a_curriculum_stage_with_a_bad_field_is_refused_naming_it(tmp_path, compose_cfg):
    with pytest.raises(ConfigError, match=r"curriculum.levels\[1\]: LevelSpec 'level2': max_orbs = 0 is out of range"):
        train(compose_cfg(["experiment=level2_orbs", "curriculum.levels=[{base:2,max_orbs:1},{base:2,max_orbs:0}]",
                           "progress=false"], tmp_path))
    assert not list(tmp_path.iterdir())


def test_curriculum_with_an_unknown_level_is_refused(tmp_path, compose_cfg):
    with pytest.raises(ConfigError, match="curriculum.levels = \\[1, 9\\] names unknown levels \\[9\\]"):
        train(compose_cfg(["experiment=curriculum", "curriculum.levels=[1,9]", "progress=false"], tmp_path))


def test_an_env_file_sets_env_keys_only_and_presets_carry_the_tuned_agent(compose_cfg):
    """``env=cartpole agent=nfq`` gets NFQ's own defaults; the tuned DQN settings are a preset."""
    nfq = compose_cfg(["env=cartpole", "agent=nfq"])
    assert "lr" not in nfq.agent and "train_freq" not in nfq.agent and nfq.agent.epochs == 100
    assert (nfq.model._target_, nfq.preprocess.frame_stack, dict(nfq.reward.terms)) == ("orbcatch.dqn.networks.mlp", 1, {})
    tuned = compose_cfg(["experiment=cartpole_dqn"])
    assert (tuned.agent.name, tuned.agent.lr, tuned.agent.train_freq, tuned.agent.gradient_steps) == ("dqn", 2.3e-3, 256, 128)
    assert tuned.model.hidden_sizes == [256, 256] and tuned.total_steps == 50000
    assert compose_cfg(["experiment=cartpole_dqn", "agent=sb3_dqn"]).agent.lr == 2.3e-3  # the same keys


def test_a_preset_with_an_agent_it_is_not_for_is_refused_in_one_line(tmp_path, compose_cfg):
    with pytest.raises(ConfigError, match=r"experiment=cartpole_dqn is a preset for agent.family in "
                                          r"\['online', 'sb3'\], but agent.family = 'nfq'") as err:
        train(compose_cfg(["experiment=cartpole_dqn", "agent=nfq", "progress=false"], tmp_path))
    assert "\n" not in str(err.value)
    assert not (tmp_path / "checkpoints").exists() and not (tmp_path / "eval.json").exists()
    cli = run_cli("train.py", "experiment=cartpole_dqn", "agent=nfq", f"run_dir={tmp_path}",
                  "hydra.run.dir=" + str(tmp_path / "h"))
    assert cli.returncode == 2 and cli.stderr.strip() == f"error: {err.value}"
