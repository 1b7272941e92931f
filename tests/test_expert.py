"""The scripted expert (orbcatch/envs/expert.py): predictions, margins over random, trajectories."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import orbcatch  # noqa: F401
from orbcatch.envs.expert import ScriptedExpert, evaluate_policy, expert_trajectories, predict_landings

ARENA2X = {"base": 2, "name": "arena2x", "arena_scale": 2.0, "max_orbs": 5}
# (level, the expert's least margin over random in mean game score on 3 evaluation episodes).
# Measured (seeds 1000000-1000002, frame skip 4): random -1.7 / -5.0 / -4.3 / -5.0 / -5.0 / -4.3,
# expert 25.0 / 15.7 / 21.0 / 23.0 / 7.0 / 2.3 on levels 1-5 and the 2x arena.
MARGINS = [(1, 20.0), (2, 10.0), (3, 10.0), (4, 10.0), (5, 5.0), (ARENA2X, 4.0)]


@pytest.mark.parametrize("level,margin", MARGINS, ids=["1", "2", "3", "4", "5", "arena2x"])
def test_expert_beats_random_by_a_wide_margin(level, margin):
    expert = evaluate_policy("expert", level, episodes=3)
    random = evaluate_policy("random", level, episodes=3)
    assert expert["return_mean"] >= random["return_mean"] + margin
    assert expert["catch_rate"] >= random["catch_rate"] + 0.4
    assert expert["bad_share"] <= 0.05  # on levels 3-5 it almost never catches a bad orb


def test_random_catches_bad_orbs_the_expert_avoids():
    random = evaluate_policy("random", 4, episodes=10)
    expert = evaluate_policy("expert", 4, episodes=3)
    assert random["bad_catches"] >= 5 and expert["bad_catches"] == 0


def test_expert_is_deterministic_for_a_seed():
    a = expert_trajectories(3, episodes=1, seed=7, frame_skip=4, max_episode_steps=300)[0]
    b = expert_trajectories(3, episodes=1, seed=7, frame_skip=4, max_episode_steps=300)[0]
    assert np.array_equal(a["actions"], b["actions"]) and np.array_equal(a["frames"], b["frames"])
    assert a["game_score"] == b["game_score"]


def test_trajectories_are_aligned_and_replay_to_the_same_score():
    traj = expert_trajectories(2, episodes=1, seed=3, frame_skip=4, max_episode_steps=400)[0]
    n = traj["length"]
    assert traj["states"].shape == (n, 40) and traj["frames"].shape == (n, 84, 84, 3)
    assert traj["actions"].shape == traj["rewards"].shape == (n,)
    blocks = traj["actions"][: n // 4 * 4].reshape(-1, 4)
    assert (blocks == blocks[:, :1]).all()  # each decision held for the 4 env steps of a frame skip
    env = gym.make("orbcatch/OrbCatch-v0", level=2, max_episode_steps=400)
    obs, _ = env.reset(seed=3)
    assert np.array_equal(obs, traj["frames"][0])
    for t, a in enumerate(traj["actions"]):
        assert np.array_equal(obs, traj["frames"][t])
        obs, reward, *_, info = env.step(int(a))
        assert reward == traj["rewards"][t]
    assert info["game_score"] == traj["game_score"] and traj["catches"] >= 5


@pytest.mark.parametrize("level,tolerance", [(2, 3.0), (5, 40.0)])
def test_landing_prediction_matches_the_physics(level, tolerance):
    """One orb (no orb-orb collisions): predicted at its spawn, checked when it reaches the rim.
    Walls (level 2) are predicted to 3 units; pegs (level 5) only roughly (no friction/spin)."""
    errors = []
    for seed in range(8):
        env = gym.make("orbcatch/OrbCatch-v0", level=level, obs_type="state", max_orbs=1)
        env.reset(seed=seed)
        core = env.unwrapped
        env.step(0)
        ((steps, x, _),) = predict_landings(env)
        for _ in range(steps):
            env.step(0)
        if core.world.orbs:
            errors.append(abs(core.world.orbs[0].body.position.x - x))
    assert len(errors) >= 6 and np.median(errors) <= tolerance


def test_expert_reads_the_goal_clock_on_level4():
    """Foreseeing the flips (the clock) scores at least what following the cue shown now does."""
    ahead = evaluate_policy("expert", 4, episodes=3)
    now = evaluate_policy("expert_cue", 4, episodes=3)
    assert ahead["return_mean"] >= now["return_mean"] - 1.0
    core = gym.make("orbcatch/OrbCatch-v0", level=4).unwrapped
    core.reset(seed=0)
    core._t, core.goal = 149, 0  # the flip happens on the step that makes _t = 150
    expert = ScriptedExpert(4)
    assert [expert._goal_at(core, s) for s in (0, 1, 150, 151)] == [0, 1, 1, 0]
    assert ScriptedExpert(4, foresee_flips=False)._goal_at(core, 1) == 0
