"""docs/assignment.md cannot drift: every command in it is composed and run here, on a tiny budget."""

from __future__ import annotations

import itertools
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
import torch

from orbcatch.config.build import env_factory
from orbcatch.experiment.checkpoint import load_checkpoint
from orbcatch.experiment.evaluation import evaluate
from orbcatch.registry import load_agent
from orbcatch.tools import debug, play_vs_agent, sanity
from orbcatch.tools.evaluate import evaluate_checkpoint
from orbcatch.training import train

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / "docs" / "assignment.md"
PYTHON = ".venv/bin/python "
RUN_DIR = "outputs/RUN_DIR"  # stands for the guide's `outputs/<run dir>`
TINY = ["total_steps=120", "agent.learning_starts=40", "agent.train_freq=4", "agent.gradient_steps=1",
        "agent.batch_size=16", "agent.buffer_size=300", "eval.every_steps=0", "eval.episodes=1", "eval.video=false",
        "checkpoint.every_steps=0", "progress=false", "torch_threads=1", "env.max_episode_steps=40"]
SMALL_FRAMES = ["env.kwargs.obs_size=[42,42]", "preprocess.resize=null"]  # OrbCatch only


def guide_commands() -> list[tuple[list[str], str | None]]:
    """(argv after the python executable, the check named by a `# fails: name` comment)."""
    text = GUIDE.read_text()
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.strip().splitlines():
            command, _, comment = line.partition("#")
            fails = re.match(r"\s*fails: (\w+)", comment)
            argv = shlex.split(command.replace("outputs/<run dir>", RUN_DIR))
            commands.append((argv, fails.group(1) if fails else None))
    return commands


COMMANDS = guide_commands()


def ids(commands) -> list[str]:
    return [" ".join(argv)[:90] for argv, _ in commands]


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory, compose_cfg) -> Path:
    """A tiny level-1 run standing for the guide's `outputs/<run dir>`."""
    run_dir = tmp_path_factory.mktemp("run")
    train(compose_cfg(["env=level1", *SMALL_FRAMES, *TINY, "eval.every_steps=60"], run_dir))
    return run_dir


def with_run(argv: list[str], run_dir: Path, out_dir: Path) -> list[str]:
    argv = [a.replace(RUN_DIR, str(run_dir)) for a in argv]
    return [str(out_dir / Path(a).name) if a.startswith("outputs/") else a for a in argv]


def test_the_guide_has_the_commands_of_every_task():
    argv = [" ".join(a) for a, _ in COMMANDS]
    for needle in ("reward.fn._target_=examples.student.reward", "preprocess.wrappers.student._target_=examples",
                   "model._target_=examples.student.network", "exploration._target_=examples.student",
                   "orbcatch.tools.sanity", "orbcatch.tools.debug", "orbcatch.tools.play_vs_agent", "experiment=level5"):
        assert any(needle in a for a in argv), needle
    assert all(a[0] in (PYTHON.strip(), ".venv/bin/tensorboard") for a, _ in COMMANDS)


TRAIN = [(a, f) for a, f in COMMANDS if a[1:2] == ["train.py"]]


@pytest.mark.parametrize("argv, fails", TRAIN, ids=ids(TRAIN))
def test_every_train_command_of_the_guide_runs(tmp_path, argv, fails, compose_cfg):
    overrides = argv[2:]
    if "-m" in overrides:  # a sweep: every combination composes (training them is the sweep tests' job)
        overrides.remove("-m")
        axes = [[f"{k}={v}" for v in vals.split(",")] for k, vals in (o.split("=", 1) for o in overrides)]
        for combo in itertools.product(*axes):
            assert compose_cfg(list(combo)).agent.family == "online"
        return
    orbcatch = compose_cfg(overrides).env.get("family") == "orbcatch"  # not CartPole (env= or experiment=)
    cfg = compose_cfg(overrides + TINY + (SMALL_FRAMES if orbcatch else []), tmp_path)
    assert np.isfinite(train(cfg))
    assert (tmp_path / "eval.json").is_file()


SANITY = [(a, f) for a, f in COMMANDS if a[1:3] == ["-m", "orbcatch.tools.sanity"] and len(a) > 3]


@pytest.mark.parametrize("argv, fails", SANITY, ids=ids(SANITY))
def test_every_sanity_command_of_the_guide_passes_or_fails_as_it_says(capsys, argv, fails):
    # the bare command (the default configuration) is tests/test_sanity.py's first test
    status = sanity.main(argv[3:] + ["torch_threads=1", "--episodes", "1", "--updates", "60"])
    out = capsys.readouterr().out
    if fails:
        assert status == 1 and re.search(rf"^FAIL  {fails}", out, re.M), out
    else:
        assert status == 0, out


def test_the_guide_commands_on_a_trained_run(tmp_path, trained_run, capsys, monkeypatch, compose_cfg):
    monkeypatch.chdir(tmp_path)
    tools = [with_run(a, trained_run, tmp_path) for a, _ in COMMANDS if a[1:3] == ["-m", "orbcatch.tools.debug"]]
    for argv in tools:
        assert debug.main(argv[3:]) == 0
    assert (tmp_path / "stack64.png").stat().st_size > 500 and (tmp_path / "q_values.gif").stat().st_size > 5000
    (evaluate_argv,) = [with_run(a, trained_run, tmp_path) for a, _ in COMMANDS if a[1:2] == ["evaluate.py"]]
    cfg = compose_cfg(evaluate_argv[2:] + ["episodes=2", "video=false"], name="evaluate")
    assert evaluate_checkpoint(cfg)["episodes"] == 2
    (play_argv,) = [with_run(a, trained_run, tmp_path) for a, _ in COMMANDS if "orbcatch.tools.play_vs_agent" in a]
    play_vs_agent.main(play_argv[3:] + ["--player", "left", "--episodes", "2"])
    assert "| mean |" in capsys.readouterr().out


def test_play_vs_agent_scores_both_on_the_same_seeds(trained_run):
    rows = play_vs_agent.play_vs_agent(str(trained_run), episodes=2, player="left", report=lambda line: None)
    state = load_checkpoint(trained_run, name="best.pt")
    agent, cfg = load_agent(state, torch.device("cpu"))
    factory, seed = env_factory(cfg), cfg.eval.seed
    scores = evaluate(lambda obs: agent.act(obs, 0.0), factory, 2, seed)["scores"]
    left = evaluate(lambda obs: np.ones(len(obs), int), factory, 2, seed)["scores"]  # sanity's always_left
    assert [r["seed"] for r in rows] == [seed, seed + 1]
    assert [r["agent"] for r in rows] == scores and [r["you"] for r in rows] == left
