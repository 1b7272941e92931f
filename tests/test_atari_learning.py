"""benchmarks/atari_learning.py: a tiny real run of its command prints the periodic evaluations
of eval.json beside the random policy on the same seeds, and bad input is one line."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import atari_learning  # noqa: E402
from atari_throughput import random_score  # noqa: E402

from orbcatch.config.compose import compose_config  # noqa: E402

pytest.importorskip("ale_py")
GAME = "ALE/RoadRunner-v5"


def test_the_overrides_compose_to_the_stated_budget():
    cfg = compose_config(atari_learning.overrides(GAME, 50_000, 3))
    assert (cfg.env.id, cfg.total_steps, cfg.seed) == (GAME, 50_000, 3)
    assert (cfg.agent.buffer_size, cfg.agent.learning_starts, cfg.agent.exploration_fraction) == (50_000, 2000, 0.2)
    assert (cfg.eval.every_steps, cfg.eval.episodes, cfg.eval.epsilon) == (10_000, 5, 0.05)
    assert cfg.model._target_.endswith("nature_cnn") and cfg.agent.double_dqn
    assert atari_learning.run_dir(Path("o"), GAME, 50_000, 3) == Path("o/roadrunner_50k_s3")


def test_a_tiny_run_prints_its_evaluations_beside_random(tmp_path, capsys):
    argv = ["--steps", "300", "--eval-every", "150", "--eval-episodes", "1", "--learning-starts", "100",
            "--out", str(tmp_path), "--override", "agent.batch_size=8", "env.max_episode_steps=400"]
    atari_learning.main(argv)
    result = json.loads((tmp_path / "roadrunner_0k_s0" / "eval.json").read_text())
    assert [h["step"] for h in result["history"]] == [150, 300] and result["env_steps"] == 300
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == f"| {GAME} | seed | at 150 | at 300 | wall-clock |"
    row = lines[2].split(" | ")
    assert row[0] == "| DQN, `experiment=atari_dqn` scaled, `agent.batch_size=8 env.max_episode_steps=400`"
    assert row[1] == "0" and row[2:4] == [f"{h['return_mean']:.0f}" for h in result["history"]]
    random, _, _ = random_score(GAME, 1, int(compose_config([]).eval.seed))
    assert lines[3].startswith(f"| random policy (1 episodes, the same seeds) | | {random:.0f} |")
    atari_learning.main([*argv, "--collect"])  # the finished run is read back, not trained again
    assert capsys.readouterr().out.strip().splitlines()[2] == lines[2]


@pytest.mark.parametrize("argv, message", [
    (["--steps", "1000", "--eval-every", "0"], "--eval-every = 0; allowed: 1 to --steps (1000)"),
    (["--collect"], "no finished run of ALE/RoadRunner-v5 at 50000 steps"),
])
def test_bad_input_is_one_line(tmp_path, argv, message):
    with pytest.raises(SystemExit, match=message.replace("(", r"\(").replace(")", r"\)")):
        atari_learning.main([*argv, "--out", str(tmp_path)])


def test_the_update_cost_is_the_cpu_time_of_real_updates():
    ms = atari_learning.update_cost(n=2, batch=4)
    assert 0.1 < ms < 60_000  # a real forward/backward pass of 1.7M parameters on 4 frames: not free, not stuck
