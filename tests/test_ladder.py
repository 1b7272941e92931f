"""The ladder presets (conf/experiment/level2..5, arena2x), the goal-cue modes, the ladder benchmark."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import orbcatch  # noqa: F401
from orbcatch.envs.levels import LEVELS, make_level
from orbcatch.envs.render import ORB_COLOURS

ROOT = Path(__file__).resolve().parents[1]
PRESETS = {"level2": 2, "level3": 3, "level4": 4, "level5": 5, "arena2x": 2}
STEPS = {"level2": 200_000, "level3": 200_000, "level4": 200_000, "level5": 50_000, "arena2x": 200_000}
TINY = ["total_steps=200", "agent.learning_starts=100", "agent.buffer_size=500", "eval.every_steps=0",
        "eval.episodes=1", "eval.video=false", "checkpoint.every_steps=0", "torch_threads=1", "progress=false"]


def composed(*overrides: str):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("config", overrides=list(overrides), return_hydra_config=True)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_composes_to_its_level_and_measured_budget(name):
    cfg = composed(f"experiment={name}")
    level = make_level(OmegaConf.to_container(cfg.env.kwargs.level, resolve=True))
    base = LEVELS[PRESETS[name]]
    if name == "arena2x":
        assert (level.arena_scale, level.max_orbs, level.name) == (2.0, 5, "arena2x")
        assert level.orb_speed == base.orb_speed and level.elasticity == base.elasticity
    else:
        assert level == base  # every field of LevelSpec N, nothing else changed
    assert cfg.total_steps == STEPS[name] and cfg.env.kwargs.obs_type == "pixels"
    assert cfg.preset.name == name and cfg.preset.env == cfg.hydra.runtime.choices.env
    header = (ROOT / "conf/experiment" / f"{name}.yaml").read_text().split("defaults:")[0]
    assert "Measured" in header and "min" in header  # what it reaches and in how long
    recipe84 = name != "level5"  # measured sparse and 84x84: 3 seeds each on levels 2-4, the arena's seed 0 (docs/ladder.md)
    assert dict(cfg.reward.terms) == ({} if recipe84 else {"potential": 1.0})
    assert cfg.hydra.runtime.choices.preprocess == ("gray84_stack4" if recipe84 else "gray64_stack4")
    assert cfg.agent.exploration_fraction == (0.4 if recipe84 else 0.1)
    drq = name != "level5"  # DrQ's pairing, 3 seeds ahead of batches of 32 without shifts (docs/ladder.md)
    assert (cfg.agent.batch_size, cfg.agent.augment) == ((128, "random_shift") if drq else (32, None))
    aux = name in ("level2", "level4", "arena2x")  # the auxiliary state loss, 3 seeds ahead of DrQ alone (docs/ladder.md)
    assert cfg.agent.aux_state_weight == (1.0 if aux else 0.0)
    fs2 = name != "level5"  # a decision every 2 frames, 200k agent steps: ahead of frame skip 4
    assert cfg.preprocess.frame_skip == (2 if fs2 else 4)


def test_a_contradicting_env_is_visible_in_the_composed_config():
    """experiment=level4 env=level2: Hydra lets the command line win, so the preset's own record
    (preset.env) and the chosen env disagree -- the check that refuses the run compares them."""
    cfg = composed("experiment=level4", "env=level2")
    assert cfg.preset.env == "level4" and cfg.hydra.runtime.choices.env == "level2"
    assert cfg.env.kwargs.level.name == "level2"  # what would silently be trained without the check


def test_train_refuses_a_preset_with_a_contradicting_env(tmp_path):
    proc = subprocess.run([sys.executable, "train.py", "experiment=level4", "env=level2", *TINY,
                           f"run_dir={tmp_path / 'run'}"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and not (tmp_path / "run" / "eval.json").exists()
    assert "experiment=level4" in proc.stderr and "env=level2" in proc.stderr


def test_tiny_run_of_each_preset(tmp_path):
    """All five presets train 200 steps in one process (Hydra's basic launcher: one import)."""
    proc = subprocess.run([sys.executable, "train.py", "-m", "hydra/launcher=basic",
                           "experiment=" + ",".join(sorted(PRESETS)), *TINY, f"hydra.sweep.dir={tmp_path}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    runs = {}  # job folders are named by their overrides (hashed when long): read the overrides instead
    for overrides in tmp_path.glob("*/.hydra/overrides.yaml"):
        (experiment,) = [o.split("=", 1)[1] for o in yaml.safe_load(overrides.read_text()) if o.startswith("experiment=")]
        runs[experiment] = overrides.parent.parent
    assert sorted(runs) == sorted(PRESETS)
    for name, run in runs.items():
        result = json.loads((run / "eval.json").read_text())
        assert result["env_steps"] == 200 and result["episodes"] == 1
        assert (run / "checkpoints" / "last.pt").is_file()
        lives = LEVELS[PRESETS[name]].lives  # an untrained greedy agent: the episode ends on lives
        assert result["misses"] <= lives and result["return_mean"] >= -lives - 10


def _band(mode, goal: int) -> np.ndarray:
    env = gym.make("orbcatch/OrbCatch-v0", level=4, show_goal_cue=mode).unwrapped
    env.reset(seed=0)
    env.goal = goal
    return env._observation()


@pytest.mark.parametrize("goal", [0, 1])
def test_goal_cue_modes_draw_the_band_they_name(goal):
    shown, wrong, frozen, hidden = (_band(m, goal) for m in (True, "wrong", "frozen", False))
    assert (shown[0] == ORB_COLOURS[goal]).all() and (wrong[0] == ORB_COLOURS[1 - goal]).all()
    assert (frozen[0] == ORB_COLOURS[0]).all() and not (hidden[0] == ORB_COLOURS[goal]).all()
    assert np.array_equal(shown[3:], wrong[3:]) and np.array_equal(shown[3:], hidden[3:])  # band only


def test_goal_cue_mode_is_checked():
    with pytest.raises(ValueError, match="show_goal_cue"):
        make_level(4, show_goal_cue="sometimes")


def test_ladder_bad_catch_count_is_exact():
    """benchmarks/ladder.py counts bad catches from eval.json: score = caught - missed - bad."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder import bad_catches, cell

    from orbcatch.envs.expert import evaluate_policy

    result = evaluate_policy("random", 4, episodes=4)
    assert bad_catches(result) == result["bad_catches"] > 0
    assert cell([1.0, 3.0, 2.0]) == "2.0 [1.0, 3.0]" and cell([]) == "not run"


def test_the_state_vector_shows_the_same_lie():
    """The goal-cue test for the state-vector agent: index 2 and the orbs' good/bad flags."""
    vectors = {}
    for mode in (True, "wrong", "frozen"):
        env = gym.make("orbcatch/OrbCatch-v0", level=4, obs_type="state", show_goal_cue=mode).unwrapped
        env.reset(seed=1)
        for _ in range(30):
            obs, *_ = env.step(0)
        env.goal = 1
        vectors[mode] = env._state_vector()
    true, wrong, frozen = vectors[True], vectors["wrong"], vectors["frozen"]
    flags = [4 + 6 * k + 4 for k in range(6) if true[4 + 6 * k + 5] == 1.0]
    assert len(flags) >= 2 and true[2] == -1.0 and wrong[2] == frozen[2] == 1.0
    assert np.array_equal(wrong[flags], -true[flags]) and np.array_equal(frozen[flags], -true[flags])
    rest = [i for i in range(len(true)) if i != 2 and i not in flags]
    assert np.array_equal(true[rest], wrong[rest])


def test_the_state_vector_hides_the_goal_without_a_cue():
    """show_goal_cue=False on level 4: index 2 is 0 and the flags are the colours, whatever the goal;
    on level 3 (the goal never changes) the same vector as with the cue shown."""
    def vector(level, mode, goal):
        env = gym.make("orbcatch/OrbCatch-v0", level=level, obs_type="state", show_goal_cue=mode).unwrapped
        env.reset(seed=1)
        for _ in range(200):  # until orbs of both colours are in the air
            env.step(0)
            if len({c for _, _, c, _ in env.world.orb_cache}) == 2:
                break
        env.goal = goal
        colours = [c for _, _, c, _ in env.world.orb_cache[:6]]
        return env._state_vector(), colours

    (h0, colours), (h1, _) = vector(4, False, 0), vector(4, False, 1)
    flags = [4 + 6 * k + 4 for k in range(len(colours))]
    assert len(set(colours)) == 2 and h0[2] == h1[2] == 0.0 and np.array_equal(h0, h1)
    assert list(h0[flags]) == [1.0 if c == 0 else -1.0 for c in colours]
    shown, _ = vector(4, True, 1)
    assert shown[2] == -1.0 and np.array_equal(shown[flags], -h0[flags])
    assert np.array_equal(vector(3, False, 0)[0], vector(3, True, 0)[0])


def test_every_ladder_benchmark_run_composes_and_passes_the_checks(tmp_path):
    """benchmarks/ladder_jobs.py: each run's overrides compose and pass every check train.py makes
    before work, so a night of benchmark runs cannot stop at a typo in its fifth job."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_jobs import jobs

    from orbcatch.config.compose import compose_config
    from orbcatch.training import prepare

    names = set()
    for job in jobs():  # one composition per job: its seeds differ only in ``seed``
        prepare(compose_config([*job.overrides, f"seed={job.seeds[-1]}", f"run_dir={tmp_path / job.name}"]))
        names.update(job.run_dir(tmp_path, seed).name for seed in job.seeds)
    assert len(names) == sum(len(j.seeds) for j in jobs()) >= 40  # no two runs share a directory
    assert not any(tmp_path.iterdir())  # the checks wrote nothing


def test_runs_measured_before_a_preset_changed_still_compose_to_what_ran():
    """The level-2/3/4 presets took DrQ's pairing (and level 4 the 84x84 recipe) after runs made with
    the presets before: those jobs pin the old settings, so rerunning one repeats that run."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_jobs import jobs

    from orbcatch.config.compose import compose_config

    by = {j.name: j for j in jobs()}

    def cfg(name):
        return compose_config([*by[name].overrides, "seed=0"])

    old4 = cfg("pix_level4")  # the 64x64 preset of 2026-12-15: 150k steps, potential shaping, batches of 32
    assert (tuple(old4.preprocess.resize), dict(old4.reward.terms), old4.total_steps) == ((64, 64), {"potential": 1.0}, 150_000)
    assert (old4.agent.exploration_fraction, old4.agent.batch_size, old4.agent.augment) == (0.1, 32, None)
    assert cfg("pix_level4_nocue").env.kwargs.level.show_goal_cue is False
    assert cfg("state_level4").agent.augment is None and cfg("cuestate_level4_shown").agent.augment is None
    # level 3's recipe on level 4: the preset until it took the auxiliary state loss (2026-12-24)
    new4 = cfg("pix84_level4_b128shift")
    # (every level-4 job before 2026-12-25's kept band pins agent.augment_keep_rows=0, checked at the end)
    preset = compose_config(["experiment=level4", "preprocess.frame_skip=4", "total_steps=100000",
                             "agent.augment_keep_rows=0", "seed=0"])
    assert preset.agent.aux_state_weight == 1.0 and new4.agent.aux_state_weight == 0.0
    drq4 = OmegaConf.to_container(new4, resolve=True)
    drq4["agent"]["aux_state_weight"] = 1.0
    assert drq4 == OmegaConf.to_container(preset, resolve=True)
    assert cfg("pix84_level4_b128shift_nocue").agent.aux_state_weight == 0.0
    old2 = cfg("pix84_level2_batch128")  # level 2 before DrQ, with only the batch changed
    assert (old2.agent.batch_size, old2.agent.augment, old2.agent.aux_state_weight) == (128, None, 0.0)
    # 2026-12-24: level 2's preset took the auxiliary state loss; the DrQ runs before it pin it off;
    # then frame skip 2 for 200k agent steps (the same game time): the runs before pin 4 and 100k
    fs2, now2 = cfg("pix84_level2_aux1_fs2"), compose_config(["experiment=level2", "seed=0"])
    assert OmegaConf.to_container(fs2, resolve=True) == OmegaConf.to_container(now2, resolve=True)
    assert (now2.preprocess.frame_skip, now2.total_steps, now2.agent.exploration_fraction) == (2, 200_000, 0.4)
    new2 = cfg("pix84_level2_aux1")
    preset2 = compose_config(["experiment=level2", "preprocess.frame_skip=4", "total_steps=100000", "seed=0"])
    assert OmegaConf.to_container(new2, resolve=True) == OmegaConf.to_container(preset2, resolve=True)
    assert preset2.agent.aux_state_weight == 1.0
    for name in ("pix84_level2_b128shift", "pix84_level2_aux3", "pix84_level2_aux1_freq2", "abl_level2_one_orb"):
        assert (cfg(name).preprocess.frame_skip, cfg(name).total_steps) == (4, 100_000 if "abl" not in name else 40_000), name
    assert (cfg("pix84_level2_aux1_long").preprocess.frame_skip, cfg("pix84_level2_aux1_long").total_steps) == (4, 200_000)
    for name in ("pix84_level2_b128shift", "pix84_level2_b128shift_long", "diag_state_level2_freq2"):
        assert cfg(name).agent.aux_state_weight == 0.0, name
    # the aux preset to 200k: only the budget, epsilon over the same first 40k steps and the saved replay differ
    long2 = OmegaConf.to_container(cfg("pix84_level2_aux1_long"), resolve=True)
    want = OmegaConf.to_container(preset2, resolve=True)
    want["total_steps"], want["agent"]["exploration_fraction"], want["checkpoint"]["save_replay"] = 200_000, 0.2, True
    assert long2 == want and 0.2 * 200_000 == preset2.agent.exploration_fraction * preset2.total_steps
    assert cfg("pix84_level2_aux3").agent.aux_state_weight == 3.0
    # 2026-12-25: level 3's preset took frame skip 2 for 200k agent steps; its runs before pin 4 and 100k
    fs2_3, now3 = cfg("pix84_level3_fs2_long"), compose_config(["experiment=level3", "seed=0"])
    assert OmegaConf.to_container(fs2_3, resolve=True) == OmegaConf.to_container(now3, resolve=True)
    assert (now3.preprocess.frame_skip, now3.total_steps, now3.agent.exploration_fraction) == (2, 200_000, 0.4)
    preset3 = compose_config(["experiment=level3", "preprocess.frame_skip=4", "total_steps=100000", "seed=0"])
    for name in ("pix84_level3_b128shift", "pix84_level3_aux1", "pix84_level3_eps20k", "pix84_level3", "pix_level3"):
        assert cfg(name).preprocess.frame_skip == 4, name
    assert OmegaConf.to_container(cfg("pix84_level3_b128shift"), resolve=True) == OmegaConf.to_container(preset3, resolve=True)
    short3 = OmegaConf.to_container(cfg("pix84_level3_fs2"), resolve=True)  # its first 100k steps are the 200k run's
    want3 = OmegaConf.to_container(now3, resolve=True)
    want3["total_steps"], want3["agent"]["exploration_fraction"] = 100_000, 0.8
    assert short3 == want3 and 0.8 * 100_000 == now3.agent.exploration_fraction * now3.total_steps
    assert (cfg("pix_level3").total_steps, cfg("pix84_level3_aux1").total_steps) == (80_000, 100_000)
    aux4 = OmegaConf.to_container(cfg("pix84_level4_aux1"), resolve=True)  # the preset at frame skip 4
    want4 = OmegaConf.to_container(preset, resolve=True)
    assert aux4 == want4
    # 2026-12-25: level 4's preset took frame skip 2 for 200k agent steps; its runs before pin 4 and 100k
    fs2_4, now4 = cfg("pix84_level4_fs2_long"), compose_config(["experiment=level4", "agent.augment_keep_rows=0", "seed=0"])
    assert OmegaConf.to_container(fs2_4, resolve=True) == OmegaConf.to_container(now4, resolve=True)
    assert (now4.preprocess.frame_skip, now4.total_steps, now4.agent.exploration_fraction) == (2, 200_000, 0.4)
    short4 = OmegaConf.to_container(cfg("pix84_level4_fs2"), resolve=True)  # its first 100k steps are the 200k run's
    want_short4 = OmegaConf.to_container(now4, resolve=True)
    want_short4["total_steps"], want_short4["agent"]["exploration_fraction"] = 100_000, 0.8
    assert short4 == want_short4
    # the preset run on to 320k: its first 200k steps are the 200k run's (epsilon over the same 80k)
    run_on4 = OmegaConf.to_container(cfg("pix84_level4_fs2_320k"), resolve=True)
    want_short4["total_steps"], want_short4["agent"]["exploration_fraction"] = 320_000, 0.25
    want_short4["checkpoint"]["save_replay"] = True
    assert run_on4 == want_short4 and int(0.25 * 320_000) == int(now4.agent.exploration_fraction * now4.total_steps) == 80_000
    # the arena with level 2's preset: only the arena's width and its orbs differ (level 5's twin: the same recipe)
    arena = OmegaConf.to_container(cfg("pix84_arena2x_fs2aux"), resolve=True)
    arena_job = OmegaConf.to_container(cfg("pix84_arena2x_fs2aux"), resolve=True)
    level2 = OmegaConf.to_container(now2, resolve=True)
    for c in (arena, level2):
        c["preset"]["name"] = c["env"]["kwargs"]["level"]["name"] = None
    assert (arena["env"]["kwargs"]["level"].pop("arena_scale"), arena["env"]["kwargs"]["level"].pop("max_orbs")) == (2.0, 5)
    assert (level2["env"]["kwargs"]["level"].pop("arena_scale"), level2["env"]["kwargs"]["level"].pop("max_orbs")) == (1.0, 3)
    assert arena == level2
    for row in ("level4", "level5"):  # state2's runs on to 300k: epsilon over the same first 6k steps
        long_s, short_s = (OmegaConf.to_container(cfg(f"{n}_{row}"), resolve=True) for n in ("state2long", "state2"))
        assert (long_s.pop("total_steps"), short_s.pop("total_steps")) == (300_000, 60_000)
        assert (long_s["agent"].pop("exploration_fraction"), short_s["agent"].pop("exploration_fraction")) == (0.02, 0.1)
        assert long_s == short_s and int(0.02 * 300_000) == int(0.1 * 60_000)
    fs2_s = OmegaConf.to_container(cfg("state2long_level4_fs2"), resolve=True)  # epsilon over the same 24k frames
    long4 = OmegaConf.to_container(cfg("state2long_level4"), resolve=True)
    assert (fs2_s["preprocess"].pop("frame_skip"), long4["preprocess"].pop("frame_skip")) == (2, 4)
    assert (fs2_s["agent"].pop("exploration_fraction"), long4["agent"].pop("exploration_fraction")) == (0.04, 0.02)
    assert fs2_s == long4
    # 2026-12-25: the arena's preset took level 2's; its runs before pin the 64x64 preset of 40k steps
    assert arena_job == OmegaConf.to_container(compose_config(["experiment=arena2x", "seed=0"]), resolve=True)
    old_arena = cfg("pix_arena2x")
    assert (tuple(old_arena.preprocess.resize), dict(old_arena.reward.terms), old_arena.total_steps) == ((64, 64), {"potential": 1.0}, 40_000)
    assert (old_arena.preprocess.frame_skip, old_arena.agent.exploration_fraction, old_arena.agent.batch_size,
            old_arena.agent.augment, old_arena.agent.aux_state_weight) == (4, 0.1, 32, None, 0.0)
    drq_arena = cfg("pix84_arena2x_b128shift")  # level 3's recipe at frame skip 4, without the aux loss
    assert (drq_arena.preprocess.frame_skip, drq_arena.total_steps, drq_arena.agent.aux_state_weight) == (4, 100_000, 0.0)
    assert cfg("state2_arena2x").agent.exploration_fraction == 0.1 and cfg("state_arena2x").total_steps == 20_000
    # 2026-12-25: level 4's preset took the kept band (agent.augment_keep_rows=2): its run is the preset,
    # and every level-4 job before it runs with the band cropped as it did
    keep4 = OmegaConf.to_container(cfg("pix84_level4_fs2_keepband"), resolve=True)
    assert keep4 == OmegaConf.to_container(compose_config(["experiment=level4", "seed=0"]), resolve=True)
    keep4["agent"]["augment_keep_rows"] = 0
    assert keep4 == OmegaConf.to_container(fs2_4, resolve=True)
    before = [j.name for j in jobs() if "experiment=level4" in j.overrides and "keepband" not in j.name]
    assert len(before) >= 15 and all(cfg(name).agent.augment_keep_rows == 0 for name in before)
    level5 = OmegaConf.to_container(cfg("pix84_level5_fs2aux"), resolve=True)
    assert level5["env"]["kwargs"]["level"]["base"] == 5 and level5["total_steps"] == arena["total_steps"] == 200_000
    assert (level5["agent"], level5["preprocess"], level5["reward"]) == (arena["agent"], arena["preprocess"], arena["reward"])
    for name in ("pix84_level4_b128shift", "pix84_level4_b128shift_nocue", "pix84_level4_aux1_nocue", "pix_level4"):
        assert cfg(name).preprocess.frame_skip == 4, name
    # its twin: only the band differs (the state the aux head predicts then hides the goal as well)
    twin4 = OmegaConf.to_container(cfg("pix84_level4_aux1_nocue"), resolve=True)
    want4["env"]["kwargs"]["level"]["show_goal_cue"] = False
    assert twin4 == want4 and aux4["env"]["kwargs"]["level"]["show_goal_cue"] is True
    # the aux preset with the Nature CNN: only the network differs
    nature2 = OmegaConf.to_container(cfg("pix84_level2_aux1_nature"), resolve=True)
    want2n = OmegaConf.to_container(compose_config(["experiment=level2", "preprocess.frame_skip=4", "total_steps=100000",
                                                  "model=nature_cnn", "seed=0"]), resolve=True)
    assert nature2 == want2n and nature2["model"]["_target_"].endswith(".nature_cnn")
    assert {k: v for k, v in nature2.items() if k != "model"} == {k: v for k, v in
                                                                  OmegaConf.to_container(preset2, resolve=True).items() if k != "model"}
    # 2026-12-16, before levels 2 and 3 took 84x84 frames and epsilon over 40%: 64x64, epsilon over 10%
    for name in ("abl_level2_one_orb", "rew_pix_level2_potential"):
        c = cfg(name)
        assert (tuple(c.preprocess.resize), c.agent.exploration_fraction, c.agent.batch_size) == ((64, 64), 0.1, 32)
    assert cfg("abl_level2_explore").agent.exploration_fraction == 0.5
    for name in ("state_level2", "state_level3", "rew_state_level2_sparse"):
        assert cfg(name).agent.exploration_fraction == 0.1
    assert cfg("state2_level3").agent.exploration_fraction == 0.4  # run on 2026-12-21, with the preset's 40%


def test_a_stopped_runs_history_read_from_tensorboard_is_its_eval_history(tmp_path, compose_cfg):
    """benchmarks/ladder_ablations.tb_history: the evaluations of a run stopped before eval.json
    (a SIGTERM'd benchmark run), read back from its TensorBoard events, are the ones eval.json has."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_ablations import tb_history

    from orbcatch.training import train

    state = ["env.kwargs.obs_type=state", "model=mlp", "preprocess=none", "preprocess.frame_skip=4"]
    tiny = [o for o in TINY if not o.startswith(("total_steps=", "eval.every_steps="))]
    cfg = compose_cfg([*tiny, *state, "total_steps=300", "eval.every_steps=100"], run_dir=tmp_path / "run")
    train(cfg)
    history = json.loads((tmp_path / "run" / "eval.json").read_text())["history"]
    read = tb_history(tmp_path / "run")
    assert [h["step"] for h in read] == [h["step"] for h in history] == [100, 200, 300]
    for got, want in zip(read, history, strict=True):
        assert got["return_mean"] == pytest.approx(want["return_mean"], abs=1e-5)
        assert got["catch_rate"] == pytest.approx(want["catch_rate"], abs=1e-5)


def test_behaviour_cloning_data_is_the_experts_own_play_at_the_agents_control_rate():
    """benchmarks/ladder_bc.py labels the training env's observations with the expert's actions:
    played through the preset's wrappers, the expert scores exactly what evaluate_policy gives it
    on the raw env with each action held 4 steps (the same seeds), and so does level 4's
    ``expert_cue`` demonstrator (``--expert expert_cue``)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_bc import demonstrations
    from ladder_jobs import STATE

    from orbcatch.envs.expert import evaluate_policy

    cfg = composed("experiment=level2", *STATE)
    obs, actions, score = demonstrations(cfg, episodes=2, seed=5)
    assert obs.shape == (len(actions), 40) and set(actions.tolist()) <= {0, 1, 2} and len(set(actions.tolist())) == 3
    level = OmegaConf.to_container(cfg.env.kwargs.level, resolve=True)
    assert score == evaluate_policy("expert", level=level, episodes=2, seed=5, frame_skip=4)["return_mean"]
    # level 4's demonstrator that follows only the band shown now plays as evaluate_policy's expert_cue
    cfg4 = composed("experiment=level4", *STATE)
    level4 = OmegaConf.to_container(cfg4.env.kwargs.level, resolve=True)
    for name in ("expert", "expert_cue"):
        got = demonstrations(cfg4, episodes=2, seed=5, expert=name)[2]
        assert got == evaluate_policy(name, level=level4, episodes=2, seed=5, frame_skip=4)["return_mean"], name


def test_behaviour_cloning_takes_overrides_and_scores_held_out_accuracy():
    """ladder_bc's trailing arguments reach the composed preset (here frame skip 2: about twice the
    agent steps of frame skip 4 on the same episodes, or more: the expert playing at the finer rate
lasts longer on these two), and its accuracy is the fraction of states
    whose greedy action is the expert's: a network that always answers NOOP (action 0) scores the
    share of NOOP among the expert's actions, exactly."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_bc import accuracy, demonstrations
    from ladder_jobs import STATE

    skip4 = demonstrations(composed("experiment=level2", *STATE), episodes=2, seed=5)[0]
    skip2 = demonstrations(composed("experiment=level2", *STATE, "preprocess.frame_skip=2"), episodes=2, seed=5)
    assert 1.8 < len(skip2[0]) / len(skip4) < 3.0
    noop = torch.nn.Linear(40, 3)
    torch.nn.init.zeros_(noop.weight)
    with torch.no_grad():
        noop.bias.copy_(torch.tensor([1.0, 0.0, 0.0]))
    assert accuracy(noop, skip2[0], skip2[1]) == pytest.approx(float(np.mean(skip2[1] == 0)))
    assert 0.0 < accuracy(noop, skip2[0], skip2[1]) < 1.0


def test_behaviour_cloning_refuses_a_bad_override_in_one_line_before_any_episode():
    """A Hydra override that names no option, and a value train.py refuses, stop ladder_bc.py with
    one line naming the key and what is allowed (no traceback, no expert episode played)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_bc import main

    for override, want in (("model=nope", "Available options in 'model': dueling_mlp"),
                           ("agent.batch_size=-3", "agent.batch_size = -3 is out of range; allowed: an integer >= 1")):
        with pytest.raises(SystemExit) as exc:
            main(["--episodes", "1", override])
        assert want in str(exc.value) and "\n" not in str(exc.value), override


def test_the_drq_table_reads_each_runs_evaluations_and_wall_clock(tmp_path):
    """benchmarks/ladder_ablations.drq_table: one row per finished run of the preset and of DrQ's
    pairing, the game score at every 20k steps, the best evaluation, the last catch rate, minutes."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_ablations import drq_table

    def write(name, seed, scores, rate, seconds):
        history = [{"step": 10_000 * (i + 1), "return_mean": s} for i, s in enumerate(scores)]
        (tmp_path / f"{name}_s{seed}").mkdir()
        (tmp_path / f"{name}_s{seed}" / "eval.json").write_text(json.dumps(
            {"history": history, "catch_rate": rate, "wall_seconds": seconds, "return_mean": scores[-1]}))

    write("pixabl_level2_res84", 2, [-3, -2.2, -1, -0.5, -1.3, -1.3, 0, -0.7, 0.4, 0.8], 0.54, 1872)
    write("pix84_level2_b128shift", 1, [-3.6, -2, -1.7, 1.5, 0.7, 1, 3.4, 3.3, 3.3, 5.7], 0.6815, 3510)
    lines = drq_table(tmp_path, {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}}})
    assert lines[0].count("| at ") == 5 and lines[0].endswith("| wall-clock |")
    assert lines[2] == "| the preset before DrQ (batches of 32, no shifts) | 2 | -2.2 | -0.5 | -1.3 | -0.7 | 0.8 | 0.8 (100k) | 54% | 31.2 min |"
    assert lines[3].endswith("| 1 | -2.0 | 1.5 | 1.0 | 3.3 | 5.7 | 5.7 (100k) | 68% | 58.5 min |")
    assert lines[4].startswith("| random / scripted expert | | -4.3 / 15.5 |") and len(lines) == 5


def test_the_paired_cue_table_tests_each_mode_against_the_band_shown(tmp_path):
    """benchmarks/ladder_cue.paired_cue_table: per mode the mean +- standard error of the scores, the
    mean per-seed difference from ``shown`` and the two-sided signed-rank p-value, here by hand: three
    seeds all 2 lower give p = 2 / 2^3 = 0.25; the random agent's row is played on the same seeds."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_cue import paired_cue_table

    run = tmp_path / "pix84_level4_b128shift_s0"
    run.mkdir()
    (run / "eval.json").write_text(json.dumps({"return_mean": -3.0}))
    scores = {"shown": [-3, -2, -4], "hidden": [-3, -2, -4], "wrong": [-5, -4, -6], "frozen": [-4, -1, -4]}
    for mode, s in scores.items():
        dest = tmp_path / "cue_paired" / f"pix84_level4_b128shift_s0_{mode}"
        dest.mkdir(parents=True)
        result = {"scores": s, "episodes": 3, "env_steps": 100_000, "catch_rate": 0.4, "catches": 10, "misses": 15}
        (dest / "eval_last.json").write_text(json.dumps(result))
    lines = paired_cue_table(tmp_path, episodes=3)
    # bad caught / episode = (catches - misses - sum of scores) / episodes: (10 - 15 + 9) / 3
    assert lines[2].endswith("| shown | -3.00 +- 0.58 | 40% | 1.33 |  |  |")
    assert lines[3].endswith("| hidden | -3.00 +- 0.58 | 40% | 1.33 | +0.00 |  |")  # equal: no test
    assert lines[4].endswith("| wrong | -5.00 +- 0.58 | 40% | 3.33 | -2.00 | 0.250 |")
    assert lines[5].endswith("| frozen | -3.00 +- 1.00 | 40% | 1.33 | +0.00 | 1.000 |")  # -1, +1, 0: no shift
    random = evaluate_policy_scores("random", 4, 3, 2_000_000)
    assert lines[6].startswith(f"| random (the same seeds) | shown | {np.mean(random):.2f} +- ")
    assert len(lines) == 9


def test_the_run_on_paired_table_tests_each_checkpoint_against_the_one_before(tmp_path):
    """benchmarks/ladder_cue.run_on_paired_table: seed 0's checkpoints along level 4's run on, each
    on the same paired episodes (the band shown): the per-episode difference from the checkpoint
    before, mean +- s.e., and the signed-rank p; three episodes all 2 higher give p = 0.25. A
    checkpoint not evaluated (480k here) has no row."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_cue import run_on_paired_table

    for name, steps, s in (("pix84_level4_fs2_long", 200_000, [1, 2, 3]), ("pix84_level4_fs2_320k", 320_000, [3, 4, 5])):
        (tmp_path / f"{name}_s0").mkdir()
        (tmp_path / f"{name}_s0" / "eval.json").write_text(json.dumps({"return_mean": 0.0, "env_steps": steps}))
        dest = tmp_path / "cue_paired" / f"{name}_s0_shown"
        dest.mkdir(parents=True)
        (dest / "eval_last.json").write_text(json.dumps({"scores": s, "episodes": 3, "env_steps": steps}))
    lines = run_on_paired_table(tmp_path, episodes=3)
    assert lines[2] == "| pix84_level4_fs2_long | 200,000 | 2.00 +- 0.58 |  |  |"
    assert lines[3] == "| pix84_level4_fs2_320k | 320,000 | 4.00 +- 0.58 | 2.00 +- 0.00 | 0.250 |" and len(lines) == 4


def test_the_paired_cue_table_sets_the_twin_trained_without_the_band_beside_its_seed(tmp_path):
    """The nocue twin plays hidden on the same seeds; its differences are from the band-seeing run of
    the same training seed, shown: here 1 higher on each of 3 seeds, p = 0.25 as above."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_cue import paired_cue_table

    result = {"episodes": 3, "env_steps": 100_000, "catch_rate": 0.5, "catches": 10, "misses": 15}
    for run, mode, s in (("pix84_level4_b128shift_s0", "shown", [-3, -2, -4]),
                         ("pix84_level4_b128shift_nocue_s0", "hidden", [-2, -1, -3])):
        (tmp_path / run).mkdir()
        (tmp_path / run / "eval.json").write_text(json.dumps({"return_mean": -3.0}))
        dest = tmp_path / "cue_paired" / f"{run[:-3]}_s0_{mode}"
        dest.mkdir(parents=True)
        (dest / "eval_last.json").write_text(json.dumps({**result, "scores": s}))
    (tmp_path / "cue_paired" / "baselines_3_2000000.json").write_text(json.dumps({}))
    lines = paired_cue_table(tmp_path, episodes=3)
    assert lines[-1] == "| trained without the band, seed 0 (100,000 steps) | hidden | -2.00 +- 0.58 | 50% | 0.33 | +1.00 | 0.250 |"  # bad: (10 - 15 + 6) / 3
    assert len(lines) == 4  # header, shown (the other modes were not evaluated here), the twin


def evaluate_policy_scores(name, level, episodes, seed):
    from orbcatch.envs.expert import evaluate_policy

    return evaluate_policy(name, level=level, episodes=episodes, seed=seed)["scores"]


def test_the_ladder_table_scores_a_flipping_goal_against_the_band_only_expert_too(tmp_path):
    """benchmarks/ladder.ladder_table: a row whose expert_cue differs from the expert (level 4: the
    expert reads the clock) gets a line under the table with (DQN - random) / (expert_cue - random);
    a row where both experts agree gets none."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import ladder
    from ladder_runs import use_record

    use_record(None)
    for name, score in (("pix84_level4_fs2_keepband", 0.6), ("pix84_level3_fs2_long", 20.2)):
        (tmp_path / f"{name}_s0").mkdir()
        (tmp_path / f"{name}_s0" / "eval.json").write_text(json.dumps(
            {"history": [], "catch_rate": 0.5, "return_mean": score, "episodes": 10, "catches": 30, "misses": 20, "scores": [score] * 10,
             "env_steps": 200_000, "wall_seconds": 600.0}))
    base = {"level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.9}, "expert_cue": {"return_mean": 14.4}},
            "level3_fs2": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 22.2}, "expert_cue": {"return_mean": 22.2}}}
    lines = ladder.ladder_table(tmp_path, base, "pixels")
    assert lines[-2] == "" and lines[-1].startswith("*level4*: the expert that follows only the goal the band shows now")
    assert lines[-1].endswith("scores 14.4; (DQN - random) / (expert_cue - random) = 0.30.")  # (0.6 + 5.4) / 19.8
    assert sum("*level" in line for line in lines) == 1 and any(line.startswith("| level3 | 1 | 20.2 |") for line in lines)


def test_the_paired_cue_table_plays_random_and_the_expert_at_the_jobs_frame_skip(tmp_path):
    """benchmarks/ladder_cue.paired_cue_table on the frame-skip-2 level-4 job: its random row is the
    random agent at frame skip 2 on the same seeds, cached apart from frame skip 4's."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_cue import paired_cue_table

    from orbcatch.envs.expert import evaluate_policy

    lines = paired_cue_table(tmp_path, job="pix84_level4_fs2", episodes=2)
    at2 = evaluate_policy("random", level=4, episodes=2, seed=2_000_000, frame_skip=2)["scores"]
    assert lines[2].startswith(f"| random (the same seeds) | shown | {np.mean(at2):.2f} +- ") and len(lines) == 5
    assert (tmp_path / "cue_paired" / "baselines_2_2000000_fs2.json").is_file()
    assert not (tmp_path / "cue_paired" / "baselines_2_2000000.json").exists()


def test_the_recipe_table_puts_a_levels_recipes_side_by_side_at_the_same_steps(tmp_path):
    """benchmarks/ladder.recipe_table (levels 3, 5 and the arena): one line per finished run of each
    recipe, game score / good caught at 20k ... 100k steps (blank where a run stopped earlier)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder import WIDE_RECIPES, recipe_table

    def write(name, seed, scores, rates):
        history = [{"step": 10_000 * (i + 1), "return_mean": s, "catch_rate": c}
                   for i, (s, c) in enumerate(zip(scores, rates, strict=True))]
        (tmp_path / f"{name}_s{seed}").mkdir()
        (tmp_path / f"{name}_s{seed}" / "eval.json").write_text(json.dumps(
            {"history": history, "catch_rate": rates[-1], "return_mean": scores[-1], "env_steps": 10_000 * len(scores)}))

    write("pix_level5", 0, [-5.0, -4.6, -4.8, -5.1, -5.1], [0.15, 0.2, 0.18, 0.17, 0.171])
    write("pix84_level5_b128shift", 2, [-4, -3.5, -3, -2.5, -2, -1.5, -1, -0.5, 0, 0.25], [0.3] * 9 + [0.456])
    lines = recipe_table(tmp_path, {"level5": {"random": {"return_mean": -4.7}, "expert": {"return_mean": 5.8}}},
                         "level5", WIDE_RECIPES["level5"])
    assert lines[0] == "| level5, pixels | seed | at 20k | at 40k | at 60k | at 80k | at 100k | final (step) |"
    assert lines[2] == "| 64x64, `reward=potential` (the preset) | 0 | -4.6 / 20% | -5.1 / 17% |  |  |  | -5.1 / 17% (50k) |"
    assert lines[3].endswith("| 2 | -3.5 / 30% | -2.5 / 30% | -1.5 / 30% | -0.5 / 30% | 0.2 / 46% | 0.2 / 46% (100k) |")
    assert lines[4].startswith("| random / scripted expert | | -4.7 / 5.8 |") and len(lines) == 5


def test_the_record_keeps_a_finished_run_and_its_evaluations_after_the_run_directory_is_gone(tmp_path):
    """benchmarks/ladder_jobs: with a record, finished() and evaluate() write what they read to it and
    answer from it once the run directory is deleted; a run directory that is there wins."""
    import shutil

    sys.path.insert(0, str(ROOT / "benchmarks"))
    import ladder_jobs as lj
    import ladder_runs as lr

    job = {j.name: j for j in lj.jobs()}["pix_level1_main"]
    out, record = tmp_path / "ladder", tmp_path / "docs" / "ladder_record.json"
    run = job.run_dir(out, 1)
    (run / "checkpoints").mkdir(parents=True)
    (run / "eval.json").write_text(json.dumps({"return_mean": 22.5, "history": [{"step": 50_000, "return_mean": 20.0}]}))
    dest = out / "cue_evals" / "pix_level1_main_s1_shown"
    dest.mkdir(parents=True)
    (dest / "eval_last.json").write_text(json.dumps({"return_mean": 21.0}))
    try:
        lr.use_record(record)
        assert [r["return_mean"] for r in lr.finished(job, out)] == [22.5]
        assert lr.evaluate(str(run), dest, [])["return_mean"] == 21.0
        lr.save_record()
        shutil.rmtree(out)
        lr.use_record(record)  # a new collect: only the record is left
        runs = lr.finished(job, out)
        assert [(r["seed"], r["return_mean"], r["history"][0]["return_mean"]) for r in runs] == [(1, 22.5, 20.0)]
        assert lr.evaluate(str(run), dest, [])["return_mean"] == 21.0  # no checkpoint: not rerun, recalled
        run.mkdir(parents=True)
        (run / "eval.json").write_text(json.dumps({"return_mean": 9.0, "history": []}))  # a reproduction
        assert [r["return_mean"] for r in lr.finished(job, out)] == [9.0]
        lr.save_record()
        assert json.loads(record.read_text())["runs"]["pix_level1_main_s1"]["return_mean"] == 9.0
        lr.use_record(None)
        shutil.rmtree(out)
        assert lr.finished(job, out) == [] and lr.evaluate(str(run), dest, []) is None
    finally:
        lr.use_record(None)


def test_collect_with_an_empty_record_option_reads_the_run_directories_only(tmp_path, monkeypatch):
    """``ladder.py collect --record ''`` turns the record off (an empty string, not the folder '.')."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import ladder
    import ladder_runs as lr

    seen = []
    monkeypatch.setattr(ladder, "collect", lambda out, images: "")
    monkeypatch.setattr(ladder, "use_record", lambda path: seen.append(path))
    monkeypatch.setattr(ladder, "save_record", lambda: None)
    ladder.main(["collect", "--out", str(tmp_path), "--record", ""])
    ladder.main(["collect", "--out", str(tmp_path), "--record", str(tmp_path / "r.json")])
    assert seen == [None, tmp_path / "r.json"] and lr.RECORD["path"] is None


def test_the_curves_label_each_group_once_whichever_seeds_were_run(tmp_path):
    """benchmarks/ladder.curves: a row whose only finished pixel run is seed 2 (of level 4's pixel
    row, the preset) still names its group in the legend, and the picture is written."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder import curves
    from ladder_runs import use_record

    use_record(None)
    run = tmp_path / "pix84_level4_fs2_keepband_s2"
    run.mkdir()
    (run / "eval.json").write_text(json.dumps({"history": [{"step": 10_000, "return_mean": -4.0},
                                                            {"step": 20_000, "return_mean": -3.0}]}))
    base = {"level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.6}}}
    labels = curves(tmp_path, base, tmp_path / "curves.png")
    assert labels == ["DQN from pixels", "expert", "random"]
    assert (tmp_path / "curves.png").stat().st_size > 10_000


def test_the_curves_draw_random_and_the_expert_at_the_pixel_rows_frame_skip(tmp_path, monkeypatch):
    """benchmarks/ladder.curves: a row whose pixel run decides every 2 frames draws the random and
    expert lines of its own baseline key (the rate of its curves), a row without one the row's."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import matplotlib.axes
    from ladder import curves
    from ladder_runs import use_record

    use_record(None)
    drawn = []
    original = matplotlib.axes.Axes.axhline
    monkeypatch.setattr(matplotlib.axes.Axes, "axhline",
                        lambda ax, y, *a, **k: (drawn.append(y), original(ax, y, *a, **k))[1])
    base = {"level3": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 24.0}},
            "level3_fs2": {"random": {"return_mean": -4.8}, "expert": {"return_mean": 22.2}},
            "level5": {"random": {"return_mean": -4.7}, "expert": {"return_mean": 5.8}}}
    curves(tmp_path, base, tmp_path / "curves.png")
    assert sorted(drawn) == [-4.8, -4.7, 5.8, 22.2]


def test_the_level5_diagnostics_take_back_one_change_each_and_are_read_against_their_own_level(tmp_path):
    """benchmarks/ladder_jobs group level5diag: state2's level-5 job plus exactly its change; the
    table reads each run's evaluations from 30k on against random and expert on the changed level."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_ablations import level5_diag_table
    from ladder_jobs import jobs
    from ladder_runs import use_record

    use_record(None)
    named = {j.name: j for j in jobs()}
    base5 = named["state2_level5"].overrides
    for name in ("diag5_nopegs", "diag5_narrow", "diag5_orbs3"):
        job = named[name]
        assert job.overrides[:len(base5)] == base5 and " ".join(job.overrides[len(base5):]) == job.extra["change"]

    def write(name, seed, scores):
        history = [{"step": 10_000 * (i + 1), "return_mean": s} for i, s in enumerate(scores)]
        (tmp_path / f"{name}_s{seed}").mkdir()
        (tmp_path / f"{name}_s{seed}" / "eval.json").write_text(json.dumps({"history": history, "return_mean": scores[-1]}))

    write("state2_level5", 0, [-5, -5, -4, -4, -3, -3])  # mean at 30k-60k: -3.5
    write("diag5_nopegs", 0, [-4, -2, 0, 2, 4, 6])  # 3.0
    write("diag5_nopegs", 1, [-4, -2, 0, 0, 0, 0])  # 0.0
    base = {"level5": {"random": {"return_mean": -4.5}, "expert": {"return_mean": 5.5}},
            "diag5_nopegs": {"random": {"return_mean": -5.0}, "expert": {"return_mean": 15.0}}}
    lines = level5_diag_table(tmp_path, base)
    assert lines[2] == "| level 5 as it is | 1 | -3.0 | -3.5 | -4.5 | 5.5 | 0.10 |"
    assert lines[3] == "| no pegs: `env.kwargs.level.obstacles=[]` | 2 | 6.0, 0.0 | 3.0, 0.0 | -5.0 | 15.0 | 0.33 |"
    assert len(lines) == 4  # the two changes without runs are left out


def test_a_200k_run_stopped_early_is_read_from_its_tensorboard_events_and_says_where_it_stopped(tmp_path):
    """benchmarks/ladder_long.drq_long_table via finished_or_stopped: a run killed before its
    eval.json (SIGTERM) still gives its evaluations, from the run's tb/ events."""
    from torch.utils.tensorboard import SummaryWriter

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import drq_long_table
    from ladder_runs import use_record

    use_record(None)
    writer = SummaryWriter(str(tmp_path / "pix84_level2_b128shift_long_s2" / "tb"))
    for step, score, rate in ((50_000, 2.0, 0.5), (100_000, 6.0, 0.7), (120_000, 8.5, 0.75)):
        writer.add_scalar("eval/return_mean", score, step)
        writer.add_scalar("eval/catch_rate", rate, step)
    writer.close()
    lines = drq_long_table(tmp_path, {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}}})
    assert lines[2] == "| 200k (stopped after 120k) | 2 | 2.0 | 6.0 | 8.5 |  |  |  |  | 8.5 (120k) | 75% |"
    assert len(lines) == 4


def test_the_aux_table_cuts_the_200k_preset_runs_at_100k_beside_the_aux_runs(tmp_path):
    """benchmarks/ladder_ablations.aux_table: the preset's 200k run read up to 100k only (best,
    catch rate and the 60k-100k mean from those evaluations), beside the aux run of the same seed."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_ablations import aux_table

    def write(name, seed, scores):
        history = [{"step": 10_000 * (i + 1), "return_mean": s, "catch_rate": s / 100} for i, s in enumerate(scores)]
        (tmp_path / f"{name}_s{seed}").mkdir()
        (tmp_path / f"{name}_s{seed}" / "eval.json").write_text(json.dumps(
            {"history": history, "catch_rate": history[-1]["catch_rate"], "return_mean": scores[-1]}))

    write("pix84_level2_b128shift_long", 0, [float(i) for i in range(20)])  # 0 ... 19, 9 at 100k
    write("pix84_level2_aux1", 0, [2.0 * i for i in range(10)])
    write("pix84_level2_aux3", 1, [3.0 * i for i in range(10)])
    write("pix84_level2_aux1_nature", 0, [0.5 * i for i in range(10)])
    write("pix84_level2_aux1_freq2", 1, [1.0 + i for i in range(10)])
    write("pix84_level2_aux1_eps20k", 2, [-1.0 - i for i in range(10)])
    lines = aux_table(tmp_path, {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}}})
    assert lines[2].endswith("| 0 | 1.0 | 3.0 | 5.0 | 7.0 | 9.0 | 9.0 (100k) | 9% | 7.0 |")  # mean of 5..9
    assert lines[3].endswith("| 0 | 2.0 | 6.0 | 10.0 | 14.0 | 18.0 | 18.0 (100k) | 18% | 14.0 |")
    assert lines[4] == ("| its weight tripled: `agent.aux_state_weight=3.0` | 1 | 3.0 | 9.0 | 15.0 | 21.0 | 27.0 "
                        "| 27.0 (100k) | 27% | 21.0 |")
    assert lines[5] == ("| with the Nature CNN: `model=nature_cnn` | 0 | 0.5 | 1.5 | 2.5 | 3.5 | 4.5 "
                        "| 4.5 (100k) | 4% | 3.5 |")
    assert lines[6] == ("| an update every 2 env steps: `agent.train_freq=2` | 1 | 2.0 | 4.0 | 6.0 | 8.0 | 10.0 "
                        "| 10.0 (100k) | 10% | 8.0 |")
    assert lines[7] == ("| epsilon over 20k steps: `agent.exploration_fraction=0.2` | 2 | -2.0 | -4.0 | -6.0 | -8.0 | -10.0 "
                        "| -1.0 (10k) | -10% | -8.0 |")
    assert lines[8].startswith("| random / scripted expert | | -4.3 / 15.5 |") and len(lines) == 9
    assert all(line.count("|") == lines[0].count("|") for line in lines)


def test_one_baseline_key_per_level_and_frame_skip():
    """benchmarks/ladder.baseline_key: every job of a level at frame skip 2 shares one random/expert
    evaluation (``<row>_fs2``), the pixel rows at frame skip 4 theirs (``<row>``), and the jobs that
    change the level (ablation, level 5's diagnostics) their own name."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder import baseline_key
    from ladder_jobs import jobs

    named = {j.name: j for j in jobs()}
    assert {baseline_key(named[n]) for n in ("pix84_level3_fs2", "pix84_level3_fs2_long")} == {"level3_fs2"}
    assert {baseline_key(named[n]) for n in ("pix84_level4_fs2", "pix84_level4_fs2_long")} == {"level4_fs2"}
    assert baseline_key(named["pix84_level2_aux1_fs2"]) == "level2_fs2"
    assert baseline_key(named["pix_level1_main"]) == "level1"
    assert baseline_key(named["diag5_nopegs"]) == "diag5_nopegs"
    keys = {baseline_key(j) for j in jobs() if j.group in ("pixels", "ablation", "level5diag") or "fs2" in baseline_key(j)}
    assert {"level1", "level2_fs2", "level3_fs2", "level4", "level4_fs2", "level5", "arena2x_fs2"} <= keys
    assert baseline_key(named["pix84_arena2x_fs2aux"]) == "arena2x_fs2" and baseline_key(named["pix_arena2x"]) == "arena2x"


def test_the_baselines_cover_each_row_at_frame_skip_4_and_2(tmp_path, monkeypatch):
    """benchmarks/ladder.baselines: a row with a job that decides every 2 frames gets its random/expert
    at frame skip 2 and at 4 (level 3's older tables read the latter), each played at that rate."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import ladder
    from ladder_runs import use_record

    import orbcatch.envs.expert as expert

    use_record(None)
    played = []
    monkeypatch.setattr(expert, "evaluate_policy",
                        lambda name, **kw: played.append((name, kw["frame_skip"])) or {"return_mean": float(kw["frame_skip"])})
    base = ladder.baselines(tmp_path)
    assert base["level3_fs2"]["expert"]["return_mean"] == 2.0 and base["level3"]["expert"]["return_mean"] == 4.0
    assert base["level4_fs2"]["random"]["return_mean"] == 2.0 and base["level4"]["random"]["return_mean"] == 4.0
    assert base["arena2x_fs2"]["expert"]["return_mean"] == 2.0 and base["arena2x"]["expert"]["return_mean"] == 4.0
    assert base["level5_fs2"]["random"]["return_mean"] == 2.0
    assert played.count(("expert", 2)) == 5  # levels 2-5 and the arena at frame skip 2, once each
    assert json.loads((tmp_path / "baselines.json").read_text()).keys() == base.keys()




@pytest.mark.parametrize("goal", [0, 1])
def test_orbs_cue_mode_draws_goodness_on_the_orbs(goal):
    """show_goal_cue="orbs": the good orbs are drawn in colour 0 whatever the goal, under a band of
    colour 0; the true goal's frame with the colours swapped, and the true state vector."""
    frames, vectors = {}, {}
    for mode in (True, "orbs"):
        env = gym.make("orbcatch/OrbCatch-v0", level=4, show_goal_cue=mode).unwrapped
        env.reset(seed=3)
        env.goal = goal
        for _ in range(40):
            env.step(0)
        frames[mode], vectors[mode] = env._observation(), env._state_vector()
        orbs = env.world.orb_cache
    assert {c for _, _, c, _ in orbs} == {0, 1}  # both colours in the air
    assert (frames["orbs"][0] == ORB_COLOURS[0]).all()
    want = frames[True].copy()
    want[:3] = frames["orbs"][:3]  # the band rows
    for c in (0, 1):  # swap the orb colours when colour 1 is the goal
        want[(frames[True] == ORB_COLOURS[c]).all(-1) & (np.arange(want.shape[0]) >= 3)[:, None]] = \
            ORB_COLOURS[c ^ goal]
    assert np.array_equal(frames["orbs"], want)
    assert np.array_equal(vectors["orbs"], vectors[True])
