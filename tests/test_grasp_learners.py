"""The other grasp learners' parts with hand-computed numbers: vision features, the wrist rotation, the
partition's Q-update, self-evaluation, interval estimation, the cascade's discretisation; and tiny runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orbcatch.grasping.cascade import arm_task, gripper_task, make_cascade, train
from orbcatch.grasping.env import GraspEnv
from orbcatch.grasping.exploration import IntervalEstimate, choose
from orbcatch.grasping.partition import episode, learners, q_update
from orbcatch.grasping.positioning import PositioningTask
from orbcatch.grasping.qtable import DynamicQTable
from orbcatch.grasping.render import Camera, object_mask, render
from orbcatch.grasping.self_evaluative import Senses, self_evaluation
from orbcatch.grasping.shapes import object_spec
from orbcatch.grasping.vision import gripper_line_features, moments


def test_image_moments_find_the_bar():
    cam = Camera(120, 30.0)
    mask = object_mask(render(cam, object_spec("bar"), (1.0, -2.0, 0.3)))
    centroid, phi, elongation = moments(mask, cam)
    assert centroid == pytest.approx([1.0, -2.0], abs=0.15) and phi == pytest.approx(0.3, abs=0.03)
    assert elongation > 0.8  # 16 x 3: (a^2 - b^2) / (a^2 + b^2) = 0.93


def test_gripper_line_features_across_the_bar():
    cam = Camera(120, 30.0)
    mask = object_mask(render(cam, object_spec("bar"), (0.0, 0.0, 0.0)))
    across = gripper_line_features(mask, cam, np.array([0.0, 0.0]), np.pi / 2)
    assert across["L"] == pytest.approx(3.0, abs=0.5) and across["D"] == pytest.approx(0.0, abs=0.2)
    assert min(across[f"theta_{i}"] for i in range(1, 5)) > 70  # the contour is square to the line
    off = gripper_line_features(mask, cam, np.array([2.0, 0.0]), np.pi / 2 + 0.6)
    assert off["D"] == pytest.approx(2.0, abs=0.2) and min(off[f"theta_{i}"] for i in range(1, 5)) < 65


def test_a_rotation_about_the_wrist_moves_the_gripper_centre():
    """Turning 10 degrees about a wrist 3 cm away moves the centre along a chord 2 * 3 * sin(5 deg) = 0.5229 cm."""
    task = PositioningTask(object_spec("bar"))
    task.gripper = np.array([1.0, 1.0, 0.0])
    task.rotate(0)
    assert np.hypot(task.gripper[0] - 1.0, task.gripper[1] - 1.0) == pytest.approx(0.5229, abs=1e-4)
    assert task.gripper[2] == pytest.approx(np.radians(10))


def test_q_update_by_hand():
    q = DynamicQTable(2)
    q.row("s2")[1] = 50.0
    q_update(q, "s1", 0, 0.0, "s2", False, alpha=0.5, gamma=0.9)  # 0.5 * (0 + 0.9 * 50) = 22.5
    q_update(q, "s2", 1, 100.0, "g", True, alpha=0.5, gamma=0.9)   # 50 + 0.5 * (100 - 50) = 75
    assert (q.value("s1", 0), q.value("s2", 1)) == (22.5, 75.0)


def test_the_partition_keeps_its_state_spaces_small():
    rng = np.random.default_rng(0)
    team, mono = learners("partition", 0.5, 0.9), learners("monolithic", 0.5, 0.9)
    for k in range(5):
        for learner_set in (team, mono):
            task = PositioningTask(object_spec("bar"))
            task.reset(np.random.default_rng(k))
            episode(learner_set, task, 200, 0.1, rng)
    assert team[0].table.n_states <= 17 * 17 and team[1].table.n_states <= 19
    assert mono[0].table.n_states > team[0].table.n_states + team[1].table.n_states


def test_self_evaluation_by_hand():
    env = GraspEnv("box", hand="parallel")  # radius 5 (the 8 x 6 box's half-diagonal), grip force 400
    good = {"n_contacts": 2, "rotation": 0.0, "shift": 0.2, "net_force": 10.0, "offset": 1.0, "quality": 0.28}
    assert self_evaluation(env, good) == (1.0, pytest.approx(0.6), True)  # 1 - 2 * 1 / 5
    turned = {**good, "rotation": np.radians(10)}
    assert self_evaluation(env, turned)[0] == -1.0 and not self_evaluation(env, turned)[2]
    pushed = {**good, "net_force": 100.0}  # > 0.2 * 400: unbalanced, unstable
    assert self_evaluation(env, pushed)[1] == -1.0


def test_senses_of_a_centred_grasp_on_the_box():
    env = GraspEnv("box", hand="parallel", step_cm=1.0, n_xy=5, n_theta=18, image_size=120)
    env.reset(seed=0)
    env.pose[:] = (0, 0, 0, 0)  # closing along x across the 8 cm side
    glob, local = Senses(env).states()
    assert glob == (0, 0) and local == (4, 1, 1, 1, 1)  # L = 8 cm -> bin 4; every contour angle >= 75


def test_interval_estimation_by_hand():
    iv = IntervalEstimate(z=1.96)
    assert iv.upper("s", 0) == np.inf
    iv.observe("s", 0, 1.0)
    iv.observe("s", 0, 3.0)  # mean 2, sample sd sqrt(2), n = 2: 2 + 1.96 * sqrt(2) / sqrt(2)
    assert iv.upper("s", 0) == pytest.approx(3.96)
    q = DynamicQTable(2)
    assert choose("interval", q, "s", np.random.default_rng(0), interval=iv) == 1  # untried: unbounded
    with pytest.raises(ValueError, match="allowed values are greedy, randomized, interval"):
        choose("boltzmann", q, "s", np.random.default_rng(0))


def test_the_cascade_discretisation():
    cascade = make_cascade(3, window=8.0, finest=0.25, alpha=0.5, gamma=0.9, strategy="greedy", epsilon=0.1)
    assert cascade.bins == [1.0, 0.5, 0.25] and cascade.k == [9, 3, 3]
    single = make_cascade(1, window=8.0, finest=0.25, alpha=0.5, gamma=0.9, strategy="greedy", epsilon=0.1)
    assert single.bins == [0.25] and single.k == [33]
    curve = train(cascade, gripper_task, 15, 0, 300, 10**6, eval_starts=5, every=15)
    assert curve[-1]["states"] <= 19 * 19 + 2 * 7 * 7 and curve[-1]["effort"] > 0
    task, _ = arm_task()
    assert task.error(np.array([1.0, 0.5]), np.array([1.0, 0.5])) == 0.0


@pytest.mark.parametrize(("env", "agent", "overrides", "figure"), [
    ("grasp_bar", "grasp_partition", {"episodes": 6, "eval_starts": 3, "max_steps": 60}, "partition.png"),
    ("grasp_box", "grasp_self_evaluative", {"episodes": 10, "eval_starts": 2}, "self_evaluative.png"),
    ("grasp_box", "grasp_cascade", {"episodes": 4, "eval_starts": 2, "max_steps": 100, "compare_exploration": False},
     "cascade.png"),
])
def test_tiny_runs_write_their_run_directory(env, agent, overrides, figure, tmp_path, compose_cfg):
    from omegaconf import open_dict

    from orbcatch.grasping.runner import run_grasping

    cfg = compose_cfg([f"env={env}", f"agent={agent}", "eval.episodes=2"])
    with open_dict(cfg):
        cfg.agent.update(overrides)
    summary = run_grasping(cfg, tmp_path)
    on_disk = json.loads((tmp_path / "eval.json").read_text())
    assert on_disk["return_mean"] == summary["return_mean"] and 0.0 <= summary["return_mean"] <= 1.0
    assert len(on_disk["compare"]) >= 2 and (tmp_path / figure).stat().st_size > 5000
    assert list((tmp_path / "tb").glob("events.out.tfevents.*"))


def test_play_writes_a_gif_and_a_png(tmp_path, capsys):
    from orbcatch.grasping.play import main

    main(["--object", "L", "--hand", "parallel", "--grasps", "2", "--size", "64", "--out", str(tmp_path / "p")])
    assert (tmp_path / "p.gif").stat().st_size > 500 and (tmp_path / "p.png").stat().st_size > 200
    assert capsys.readouterr().out.count("contacts, epsilon") == 2


@pytest.mark.slow
def test_the_partition_learns_where_the_monolithic_learner_does_not():
    """The docs' comparison at full budget (about a minute): benchmarks/grasp_figures.py --only partition."""
    from orbcatch.grasping.partition import run_partition
    from orbcatch.grasping.runner import EXPERIMENTS

    rows = run_partition({"object": "bar"}, dict(EXPERIMENTS["grasp_partition"]), 0, 10, 10**6).summary["compare"]
    assert rows["partition"]["success_rate"] >= 0.9 and rows["monolithic"]["success_rate"] < 0.5
    assert rows["partition"]["states_visited"] * 10 < rows["monolithic"]["states_visited"]


def test_the_arm_cannot_move_into_its_obstacles():
    from orbcatch.grasping.cascade import arm_blocked
    from orbcatch.tabular.arm import Arm

    arm = Arm()  # obstacle (1.0, 1.1, r 0.3): the arm stretched towards it at theta_1 = 47.7 deg hits it
    assert arm_blocked(arm, np.array([np.arctan2(1.1, 1.0), 0.0])) and not arm_blocked(arm, np.array([0.1, 0.0]))
    assert arm_blocked(arm, np.array([-0.1, 0.0]))  # past joint 1's limit
    task, _ = arm_task()
    task.position, task.target = np.array([np.arctan2(1.1, 1.0) - 0.3, 0.0]), np.zeros(2)
    before = task.position.copy()
    task.move(0, 0.3)  # theta_1 + 0.3: into the obstacle, refused
    assert np.array_equal(task.position, before)
