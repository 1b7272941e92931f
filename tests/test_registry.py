"""One agent registry: every family through it, an outside agent registered by a dotted path."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from orbcatch.errors import ConfigError
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.registry import AGENTS, AgentSpec, load_agent, lookup

ROOT = Path(__file__).resolve().parents[1]
TOY = "tests.plugins.toy_agent.SPEC"


def test_every_built_in_family_has_a_spec_and_checkpointed_ones_can_be_rebuilt():
    assert sorted(AGENTS) == ["nfq", "online", "sb3", "tabular"]
    for family, spec in AGENTS.items():
        assert isinstance(spec, AgentSpec)
        assert (spec.train is None) != (spec.run is None), family  # one way to run
    assert [f for f, s in AGENTS.items() if s.build is None] == ["tabular"]


def test_train_py_starts_without_importing_sb3_which_only_its_own_runs_load():
    code = ("import sys, train; from orbcatch.registry import AGENTS; loaded = 'stable_baselines3' in sys.modules; "
            "AGENTS['sb3'].build; from orbcatch.baselines import sb3_dqn; "
            "print(loaded, 'stable_baselines3' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.stdout.split() == ["False", "True"], done.stderr[-2000:]


def test_a_toy_agent_registered_by_its_dotted_path_trains_through_train_py(tmp_path):
    run_dir = tmp_path / "toy"
    out = subprocess.run([sys.executable, "train.py", "env=cartpole", f"agent.family={TOY}", "agent.name=bandit",
                          f"run_dir={run_dir}", "total_steps=400", "eval.every_steps=200", "eval.episodes=2",
                          "eval.video=false", "checkpoint.every_steps=0", "progress=false"],
                         cwd=ROOT, capture_output=True, text=True, timeout=240)
    assert out.returncode == 0, out.stderr[-2000:]
    result = json.loads((run_dir / "eval.json").read_text())
    assert result["agent"] == "bandit" and result["env_steps"] == 400
    assert sum(result["pulls"]) == 400  # the toy loop ran every step
    assert [h["step"] for h in result["history"]] == [200, 400]
    assert (run_dir / "tb").is_dir() and (run_dir / "checkpoints" / "last.pt").is_file()
    # and back, through the registry: an agent outside orbcatch.* is built only when the user trusts it
    agent, cfg = load_agent(load_checkpoint(run_dir, trusted=[TOY]), torch.device("cpu"))
    assert sum(agent.count) == 400 and cfg.agent.family == TOY
    evaluated = subprocess.run([sys.executable, "evaluate.py", f"checkpoint={run_dir}", "which=last",
                                "episodes=2", "video=false", f"trusted_targets=[{TOY}]"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert evaluated.returncode == 0, evaluated.stderr[-2000:]
    assert json.loads((run_dir / "eval_last.json").read_text())["episodes"] == 2


@pytest.mark.parametrize("family, message", [
    ("nope", "agent.family = 'nope' is unknown; allowed: ['nfq', 'online', 'sb3', 'tabular']"),
    ("tests.plugins.toy_agent.nothing", "cannot be imported"),
    ("tests.plugins.toy_agent.BanditAgent", "is a type, not an AgentSpec"),
])
def test_unknown_families_are_one_line(family, message):
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        lookup(family)
