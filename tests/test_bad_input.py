"""Issue 14, item 4/5: every bad input is refused before any work, in one line naming the key,
leaving no run files -- for every agent family; the tools' own keys likewise."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import open_dict

from orbcatch.errors import OrbCatchError
from orbcatch.tools.evaluate import evaluate_checkpoint
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
DQN = ["experiment=cartpole_dqn", "total_steps=300", "agent.learning_starts=100", "agent.buffer_size=500",
       "progress=false", "eval.video=false", "torch_threads=1"]
NFQ = ["agent=nfq", "env=cartpole", "total_steps=300", "progress=false", "eval.video=false"]
SB3 = [*DQN, "agent=sb3_dqn"]
TREES = ["agent=fqi_trees", "env=cartpole", "total_steps=300", "progress=false", "eval.video=false"]
VI = ["agent=value_iteration", "env=gridworld_4x3", "progress=false"]

CASES = [  # (base, override, the key the one line must name); each one trained, crashed or was ignored before
    (SB3, "eval.seed=-1", "eval.seed = -1"),
    (TREES, "torch_threads=-1", "torch_threads = -1"),
    (DQN, "eval.seed=-1", "eval.seed = -1"),
    (DQN, "eval.episodes=2.5", "eval.episodes = 2.5"),
    (NFQ, "eval.episodes=2.5", "eval.episodes = 2.5"),
    (DQN, "torch_threads=-1", "torch_threads = -1"),
    (DQN, "+foo=1", "unknown config key(s) ['foo']"),
    (NFQ, "+foo=1", "unknown config key(s) ['foo']"),
    (VI, "+foo=1", "unknown config key(s) ['foo']"),
    (VI, "device=tpu", "device = 'tpu'"),
    (VI, "total_steps=-5", "total_steps = -5"),
    (VI, "resume=/nonexistent/run", "resume = '/nonexistent/run'"),
    (["agent=dqn", "env=gridworld_4x3", "progress=false"], None, "env=gridworld_4x3"),
    (DQN, "eval.video=sometimes", "eval.video = 'sometimes'"),
    (DQN, "checkpoint.save_replay=1", "checkpoint.save_replay = 1"),
    (DQN, "eval.stop_at_threshold=1", "eval.stop_at_threshold = 1"),
    (NFQ, "eval.stop_at_threshold=true", "eval.stop_at_threshold = True"),
    (DQN, "env.threshold=null eval.stop_at_threshold=true", "has no env.threshold"),
]


@pytest.mark.parametrize("base, override, key", CASES, ids=[f"{b[0]}|{b[-1] if b is SB3 else ''}|{o}" for b, o, _ in CASES])
def test_bad_input_is_one_line_naming_the_key_before_any_work(tmp_path, compose_cfg, base, override, key):
    run_dir = tmp_path / "run"
    with pytest.raises(OrbCatchError) as err:
        train(compose_cfg([*base, *(override.split() if override else [])], run_dir))
    assert key in str(err.value) and "\n" not in str(err.value)
    assert not run_dir.exists()  # no run dir, no TensorBoard file, no checkpoint


def test_value_iteration_that_cannot_converge_is_refused(tmp_path, compose_cfg):
    cfg = compose_cfg(VI, tmp_path / "run")
    with open_dict(cfg):  # two states swapping forever, reward 1 each step: no terminal anywhere
        cfg.env = {"family": "tabular", "name": "explicit", "P": [[[0, 1]], [[1, 0]]], "R": [1.0, 1.0]}
        cfg.agent.gamma = 1.0
    with pytest.raises(OrbCatchError, match=r"agent.gamma = 1.0 with 2 state\(s\) that reach no terminal state"):
        train(cfg)
    assert not (tmp_path / "run").exists()
    with open_dict(cfg):
        cfg.agent.gamma = 0.9  # discounted: converges, runs
    train(cfg)
    result = json.loads((tmp_path / "run" / "eval.json").read_text())
    assert result["iterations"] < 1000 and result["values"][0] == pytest.approx([10.0, 10.0], abs=1e-4)  # 1 / (1 - 0.9)


EVALUATE_CASES = [
    ([], "no checkpoint given"),
    (["checkpoint=/nonexistent.pt", "seed=-1"], "seed = -1"),
    (["checkpoint=/nonexistent.pt", "epsilon=5"], "epsilon = 5"),
    (["checkpoint=/nonexistent.pt", "episodes=2.5"], "episodes = 2.5"),
    (["checkpoint=/nonexistent.pt", "which=middle"], "which = 'middle'"),
    (["checkpoint=/nonexistent.pt", "device=tpu"], "device = 'tpu'"),
]


@pytest.mark.parametrize("overrides, key", EVALUATE_CASES)
def test_evaluate_refuses_bad_keys_in_one_line(compose_cfg, overrides, key):
    with pytest.raises(OrbCatchError) as err:
        evaluate_checkpoint(compose_cfg(overrides, name="evaluate"))
    assert key in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("script, args, key", [
    ("train.py", ["torch_threads=-1"], "torch_threads = -1"),
    ("train.py", ["+foo=1"], "unknown config key(s) ['foo']"),
    ("train.py", ["agent=dqn", "env=gridworld_4x3"], "env=gridworld_4x3"),
    ("evaluate.py", [], "no checkpoint given"),
    ("evaluate.py", ["checkpoint=/nonexistent.pt", "seed=-1"], "seed = -1"),
])
def test_the_command_line_prints_one_line_and_exits_2(tmp_path, script, args, key):
    run_dir = tmp_path / "run"
    extra = [f"run_dir={run_dir}", f"hydra.run.dir={tmp_path / 'h'}"] if script == "train.py" else []
    out = subprocess.run([sys.executable, script, *args, *extra], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr[-2000:]
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and key in lines[0]
    assert not run_dir.exists()
