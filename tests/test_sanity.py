"""The sanity command and the debugging tools: pass on the default config, fail by name on broken ones."""

from __future__ import annotations

import re

import numpy as np
import pytest

from orbcatch.config.build import env_factory
from orbcatch.experiment.debug import BACKGROUND, CHOSEN, PANEL_WIDTH, annotate, frame_stack_grid
from orbcatch.experiment.evaluation import evaluate
from orbcatch.tools.sanity import main, run_sanity

CARTPOLE = ["experiment=cartpole_dqn", "torch_threads=1"]  # the tuned DQN on CartPole: seconds


def statuses(results) -> dict[str, str]:
    return {r.name: r.status for r in results}


def test_sanity_passes_on_the_default_configuration(compose_cfg):
    lines: list[str] = []
    cfg = compose_cfg(["torch_threads=1"])
    results = run_sanity(cfg, episodes=2, report=lines.append)
    assert statuses(results) == {"config": "PASS", "plugins": "PASS", "overfit_batch": "PASS",
                                 "loss_decreases": "PASS", "target_network": "PASS",
                                 "random_agent": "INFO", "always_left": "INFO"}
    # (total_steps - learning_starts) // target_update_interval syncs; the baselines are the
    # evaluation protocol's own numbers
    syncs = (cfg.total_steps - cfg.agent.learning_starts) // cfg.agent.target_update_interval
    assert f"{syncs} syncs after learning starts" in lines[4]
    left = evaluate(lambda obs: np.ones(len(obs), int), env_factory(cfg), 2, cfg.eval.seed)
    assert f"game score {left['return_mean']:.2f} +- {left['return_std']:.2f}" in lines[6]
    first, last = map(float, re.search(r": ([\d.e-]+) -> ([\d.e-]+) after", lines[3]).groups())
    assert last < 0.5 * first


@pytest.mark.parametrize("overrides, failed, match", [
    (["agent.lr=1e-9"], {"loss_decreases"}, "is agent.lr = 1e-09 too small"),
    (["agent.lr=0"], {"config", "loss_decreases"}, "agent.lr = 0 is out of range"),
    (["agent.target_update_interval=100000000"], {"target_network"}, "the target network never syncs"),
    (["model._target_=tests.plugins.student_broken.BlindQNetwork"], {"overfit_batch"},
     "does forward\\(\\) use its input"),
])
def test_sanity_fails_naming_the_check(capsys, overrides, failed, match):
    assert main(CARTPOLE + overrides + ["--episodes", "1", "--updates", "60"]) == 1
    out = capsys.readouterr().out
    for name in failed:
        assert re.search(rf"^FAIL  {name}", out, re.M)
    assert re.search(match, out)
    summary = out.strip().splitlines()[-1]
    assert re.match(r"\d of 5 checks passed \(failed: ", summary) and all(name in summary for name in failed)


def test_sanity_refuses_a_broken_plugin_in_one_line(capsys):
    assert main(CARTPOLE + ["exploration._target_=tests.plugins.student_broken.float_actions"]) == 1
    out = capsys.readouterr().out
    assert "FAIL  plugins         exploration tests.plugins.student_broken.float_actions returned dtype float64" in out


def test_frame_stack_grid_puts_the_frames_side_by_side():
    obs = np.arange(4 * 5 * 6, dtype=np.uint8).reshape(4, 5, 6)
    grid = frame_stack_grid(obs)
    assert grid.shape == (5, 4 * 6 + 3 * 2)
    np.testing.assert_array_equal(grid[:, 8:14], obs[1])
    assert (grid[:, 6:8] == 128).all()
    assert frame_stack_grid(np.zeros(40, np.float32)) is None  # a state vector is not an image


def test_annotate_draws_one_bar_per_action_the_chosen_one_highlighted():
    frame = np.zeros((40, 50, 3), np.uint8)
    image = annotate(frame, [0.1, 0.5, -0.2], action=1, names=["NOOP", "LEFT", "RIGHT"])
    assert image.shape == (90, 50 + PANEL_WIDTH, 3)  # 3 rows of 20 px + header
    # bars at y = top + 12 .. top + 16, top = 20 + 20 i; lengths (q - min) / (max - min) of 138 px
    assert tuple(image[34, 50 + 6 + 137]) == BACKGROUND  # NOOP: 0.3 / 0.7 of the bar, not the full width
    assert tuple(image[34, 50 + 6 + 50]) != BACKGROUND
    assert tuple(image[54, 50 + 6 + 137]) == CHOSEN  # LEFT: the largest Q, full length, yellow
    assert tuple(image[74, 50 + 6 + 20]) == BACKGROUND  # RIGHT: the smallest Q, no bar
