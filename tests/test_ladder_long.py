"""The long-run tables of the ladder benchmark (benchmarks/ladder_long.py): each table's rows, cells,
late means and game-time re-counts from finished runs' eval.json written here."""

from __future__ import annotations

import json
import sys
from functools import partial
from pathlib import Path

import pytest
from omegaconf import OmegaConf

ROOT = Path(__file__).resolve().parents[1]


def _write_scores(out, name, seed, scores, rate):
    """A finished run's eval.json: one evaluation every 10k steps, the last catch rate."""
    history = [{"step": 10_000 * (i + 1), "return_mean": s} for i, s in enumerate(scores)]
    (out / f"{name}_s{seed}").mkdir()
    (out / f"{name}_s{seed}" / "eval.json").write_text(json.dumps(
        {"history": history, "catch_rate": rate, "return_mean": scores[-1]}))


def test_the_drq_long_table_sets_the_200k_run_beside_the_100k_runs(tmp_path):
    """benchmarks/ladder_long.drq_long_table: the 200k run's evaluations at 50k-200k, its best
    evaluation and last catch rate, under the 100k runs' rows (empty cells past 100k)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import drq_long_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level2_b128shift", 1, [float(i) for i in range(10)], 0.68)
    write("pix84_level2_b128shift_long", 1, [float(i) for i in range(20)], 0.754)
    lines = drq_long_table(tmp_path, {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}}})
    assert lines[2] == "| 100k (the preset's runs) | 1 | 4.0 | 9.0 |  |  |  |  |  | 9.0 (100k) | 68% |"
    assert lines[3] == "| 200k | 1 | 4.0 | 9.0 | 11.0 | 13.0 | 15.0 | 17.0 | 19.0 | 19.0 (200k) | 75% |"
    assert lines[4].startswith("| random / scripted expert | | -4.3 / 15.5 |") and len(lines) == 5


def test_the_aux_long_table_sets_each_200k_run_with_its_mean_over_160k_to_200k(tmp_path):
    """benchmarks/ladder_long.aux_long_table: the 200k runs with and without the aux loss,
    the mean of each run's evaluations from 160k on in the last column."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import aux_long_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level2_b128shift_long", 0, [float(i) for i in range(20)], 0.70)
    write("pix84_level2_aux1_long", 0, [float(i) + 1.5 for i in range(20)], 0.80)
    write("pix84_level2_aux1_eps20k_long", 2, [20.0 - i for i in range(20)], 0.60)  # falling: best is the first
    write("pix84_level2_aux1_fs2", 1, [float(i) + 0.5 for i in range(20)], 0.75)  # counted in agent steps here
    lines = aux_long_table(tmp_path, {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}}})
    assert lines[2] == "| DrQ's pairing, no aux loss | 0 | 4.0 | 9.0 | 11.0 | 13.0 | 15.0 | 17.0 | 19.0 | 19.0 (200k) | 70% | 17.0 |"
    assert lines[3] == ("| with the aux loss (the preset at frame skip 4) | 0 | 5.5 | 10.5 | 12.5 | 14.5 | 16.5 | 18.5 | 20.5 | 20.5 (200k) "
                        "| 80% | 18.5 |")
    assert lines[4] == ("| the aux loss, epsilon over 20k: `agent.exploration_fraction=0.1` | 2 | 16.0 | 11.0 | 9.0 | 7.0 "
                        "| 5.0 | 3.0 | 1.0 | 20.0 (10k) | 60% | 3.0 |")
    assert lines[5] == ("| the aux loss at frame skip 2 (the same updates, half the game time) | 1 | 4.5 | 9.5 | 11.5 | 13.5 "
                        "| 15.5 | 17.5 | 19.5 | 19.5 (200k) | 75% | 17.5 |")
    assert lines[6].startswith("| random / scripted expert | | -4.3 / 15.5 |") and len(lines) == 7


def test_the_frame_skip_table_puts_frame_skip_2_evaluations_at_the_same_game_time(tmp_path):
    """benchmarks/ladder_long.frame_skip_table: a frame-skip-2 run's evaluation after N agent steps
    sits in the column of N / 2 steps at frame skip 4 (the same frames of game time), and its mean
    from 60k on covers its agent steps 120k-200k."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import frame_skip_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level2_aux1", 0, [float(i) for i in range(10)], 0.70)
    write("pix84_level2_aux1_fs2", 1, [float(i) for i in range(20)], 0.80)  # agent steps 10k ... 200k
    base = {"level2": {"random": {"return_mean": -4.3}, "expert": {"return_mean": 15.5}},
            "level2_fs2": {"random": {"return_mean": -3.9}, "expert": {"return_mean": 16.2}}}
    lines = frame_skip_table(tmp_path, base)
    assert lines[2] == ("| frame skip 4 (the preset before, 100k agent steps) | 0 | 1.0 | 3.0 | 5.0 | 7.0 | 9.0 | 9.0 (100k) "
                        "| 70% | 7.0 |")
    assert lines[3] == ("| frame skip 2 (the preset now, 200k agent steps) | 1 | 3.0 | 7.0 | 11.0 | 15.0 "
                        "| 19.0 | 19.0 (100k) | 80% | 15.0 |")
    assert lines[4].startswith("| random / scripted expert | | -4.3 / 15.5 |")
    assert lines[5].startswith("| random / at frame skip 2 | | -3.9 / 16.2 |") and len(lines) == 6


@pytest.mark.parametrize("row", ["level3", "level4"])
def test_the_frame_skip_2_table_sets_the_200k_run_under_the_100k_run_in_agent_steps(tmp_path, row):
    """benchmarks/ladder_long.fs2_long_table: both frame-skip-2 jobs in agent steps (no re-count),
    the 100k run's cells past 100k empty and its late mean blank; random / expert at each rate."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import fs2_long_table

    write = partial(_write_scores, tmp_path)
    write(f"pix84_{row}_fs2", 0, [float(i) for i in range(10)], 0.82)
    write(f"pix84_{row}_fs2_long", 0, [float(i) for i in range(20)], 0.85)
    other = "level4" if row == "level3" else "level3"
    write(f"pix84_{other}_fs2_long", 1, [float(i) for i in range(20)], 0.81)  # not in this level's table
    base = {row: {"random": {"return_mean": -4.9}, "expert": {"return_mean": 24.0}},
            f"{row}_fs2": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 22.2}}}
    lines = fs2_long_table(tmp_path, base, row)
    assert lines[0].startswith(f"| level {row[-1]}, pixels, frame skip 2, agent steps |")
    assert lines[0].endswith("| best (step) | good caught, last | mean at 160k-200k |")
    assert lines[2] == "| 100k agent steps (half the preset's game time) | 0 | 4.0 | 9.0 |  |  |  |  |  | 9.0 (100k) | 82% |  |"
    assert lines[3] == ("| 200k agent steps (the preset's game time) | 0 | 4.0 | 9.0 | 11.0 | 13.0 | 15.0 | 17.0 | 19.0 "
                        "| 19.0 (200k) | 85% | 17.0 |")
    assert lines[4].startswith("| random / scripted expert at frame skip 4 | | -4.9 / 24.0 |")
    assert lines[5].startswith("| random / at frame skip 2 | | -4.9 / 22.2 |") and len(lines) == 6


def test_the_run_on_table_sets_the_320k_run_under_the_200k_runs_with_its_mean_from_280k(tmp_path):
    """benchmarks/ladder_long.level4_run_on_table: agent steps as logged, the 200k run's cells past
    200k empty and its mean from 280k blank; the 320k run's mean over its evaluations 280k-320k."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import level4_run_on_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level4_fs2_long", 2, [float(i) for i in range(20)], 0.57)
    write("pix84_level4_fs2_320k", 0, [float(i) for i in range(32)], 0.66)
    lines = level4_run_on_table(tmp_path, {"level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.9}}})
    assert lines[0].endswith("| best (step) | good caught, last | mean at 280k-320k |")
    assert lines[2] == ("| 200k agent steps (the preset before the kept band) | 2 | 9.0 | 15.0 | 19.0 |  |  |  | 19.0 (200k) "
                        "| 57% |  |")
    assert lines[3] == ("| 320k agent steps: `total_steps=320000 agent.exploration_fraction=0.25` | 0 | 9.0 | 15.0 | 19.0 "
                        "| 23.0 | 27.0 | 31.0 | 31.0 (320k) | 66% | 29.0 |")
    assert lines[4].startswith("| random / at frame skip 2 | | -5.4 / 23.9 |") and len(lines) == 5


def test_the_state_long_table_sets_the_300k_run_under_the_60k_run(tmp_path):
    """benchmarks/ladder_long.state_long_table: the 60k run's cells past 60k empty, the 300k run's
    mean over its evaluations from 250k on; random / expert of the row at frame skip 4."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import state_long_table

    write = partial(_write_scores, tmp_path)
    write("state2_level4", 1, [float(i) for i in range(6)], 0.70)
    write("state2long_level4", 1, [float(i) for i in range(30)], 0.90)
    write("state2long_level4_fs2", 0, [2.0] * 30, 0.80)
    base = {"level4": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.6}},
            "level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.9}}}
    lines = state_long_table(tmp_path, base, "level4")
    assert lines[2] == "| 60k steps | 1 | 1.0 | 5.0 |  |  |  |  |  | 5.0 (60k) | 70% |  |"
    assert lines[3] == ("| 300k steps: `total_steps=300000 agent.exploration_fraction=0.02` | 1 | 1.0 | 5.0 | 9.0 | 14.0 "
                        "| 19.0 | 24.0 | 29.0 | 29.0 (300k) | 90% | 26.5 |")
    assert lines[4].startswith("| 300k agent steps at frame skip 2: ") and lines[4].endswith("| 0 | 2.0 | 2.0 | 2.0 | 2.0 "
                                                                                              "| 2.0 | 2.0 | 2.0 | 2.0 (10k) | 80% | 2.0 |")
    assert lines[5].startswith("| random / scripted expert | | -5.4 / 23.6 |")
    assert lines[6].startswith("| random / at frame skip 2 | | -5.4 / 23.9 |") and len(lines) == 7
    level5 = state_long_table(tmp_path, {"level5": {"random": {"return_mean": -4.7}, "expert": {"return_mean": 5.8}}}, "level5")
    assert len(level5) == 3 and level5[2].startswith("| random / scripted expert | | -4.7 / 5.8 |")  # no runs, no fs2 row


def test_the_wide_fs2_table_puts_the_arena_at_frame_skip_2_at_the_same_game_time(tmp_path):
    """benchmarks/ladder_long.wide_fs2_table: the arena's frame-skip-2 run (200k agent steps) in the
    columns of half its agent steps, beside level 3's recipe at frame skip 4; baselines at each rate."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import wide_fs2_table

    write = partial(_write_scores, tmp_path)
    write("pix84_arena2x_b128shift", 0, [-4.0 + 0.1 * i for i in range(10)], 0.29)
    write("pix84_arena2x_fs2aux", 0, [-4.0 + 0.5 * i for i in range(20)], 0.60)
    write("pix84_level5_fs2aux", 0, [9.0] * 20, 0.9)  # another row's run: not in the arena's table
    base = {"arena2x": {"random": {"return_mean": -4.0}, "expert": {"return_mean": 3.2}},
            "arena2x_fs2": {"random": {"return_mean": -4.1}, "expert": {"return_mean": 3.5}}}
    lines = wide_fs2_table(tmp_path, base, "arena2x")
    assert lines[2] == ("| level 3's recipe at frame skip 4 (100k agent steps) | 0 | -3.9 | -3.7 | -3.5 | -3.3 | -3.1 "
                        "| -3.1 (100k) | 29% | -3.3 |")
    assert lines[3] == ("| frame skip 2 (200k agent steps) and the aux loss (level 2's and 4's presets) | 0 | -2.5 | -0.5 | 1.5 | 3.5 "
                        "| 5.5 | 5.5 (100k) | 60% | 3.5 |")
    assert lines[4].startswith("| random / scripted expert | | -4.0 / 3.2 |")
    assert lines[5].startswith("| random / at frame skip 2 | | -4.1 / 3.5 |") and len(lines) == 6


def test_the_fs2_why_table_sets_each_variant_under_the_frame_skip_2_run(tmp_path):
    """benchmarks/ladder_long.fs2_why_table: the level-3 frame-skip-2 run, then a row per run of group
    fs2why labelled with its one change, which composes to the 100k run with exactly that changed."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_jobs import jobs
    from ladder_long import fs2_why_table
    from ladder_runs import compose, use_record

    use_record(None)
    named = {j.name: j for j in jobs()}
    ref = OmegaConf.to_container(compose(named["pix84_level3_fs2"].overrides), resolve=True)
    # (name, section, key, the frame-skip-2 run's value, frame skip 4's put back)
    variants = (("eps40k", "agent", "exploration_fraction", 0.8, 0.4), ("g0995", "agent", "gamma", 0.99, 0.995),
                ("stack8", "preprocess", "frame_stack", 4, 8), ("nstep6", "agent", "n_step", 3, 6),
                ("target2k", "agent", "target_update_interval", 1000, 2000))
    for name, section, key, before, value in variants:
        cfg = OmegaConf.to_container(compose(named[f"pix84_level3_fs2_{name}"].overrides), resolve=True)
        assert (ref[section][key], cfg[section].pop(key)) == (before, value), name
        ref_rest = {k: v for k, v in ref[section].items() if k != key}
        assert ref_rest == cfg[section] and {k: v for k, v in cfg.items() if k != section} == \
            {k: v for k, v in ref.items() if k != section}, name
    assert [j.name for j in jobs() if j.group == "fs2why"] == [f"pix84_level3_fs2_{v[0]}" for v in variants]
    write = partial(_write_scores, tmp_path)
    write("pix84_level3_fs2", 0, [float(i) for i in range(10)], 0.82)
    write("pix84_level3_fs2_g0995", 1, [10.0 - i for i in range(10)], 0.50)
    lines = fs2_why_table(tmp_path, {"level3_fs2": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 22.2}}})
    assert lines[2] == "| frame skip 2, epsilon over 80k (pix84_level3_fs2) | 0 | 1.0 | 3.0 | 5.0 | 7.0 | 9.0 | 9.0 (100k) | 82% | 7.0 |"
    assert lines[3] == ("| gamma 0.995 (frame skip 4's horizon in frames): `agent.gamma=0.995` | 1 | 9.0 | 7.0 | 5.0 | 3.0 "
                        "| 1.0 | 10.0 (10k) | 50% | 3.0 |")
    assert lines[4].startswith("| random / at frame skip 2 | | -4.9 / 22.2 |") and len(lines) == 5


def test_the_480k_table_sets_the_resumed_run_under_the_320k_run_with_its_mean_from_440k(tmp_path):
    """benchmarks/ladder_long.level4_480k_table: the 320k run's cells past 320k empty; the 480k run's
    mean over its evaluations 440k-480k. A copy not yet resumed to 480k is not read as the 480k run."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import level4_480k_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level4_fs2_320k", 0, [float(i) for i in range(32)], 0.69)
    base = {"level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.9}}}
    copy = tmp_path / "pix84_level4_fs2_480k_s0"
    copy.mkdir()
    (copy / "eval.json").write_text(json.dumps({"history": [], "catch_rate": 0.69, "return_mean": 31.0, "env_steps": 320_000}))
    assert len(level4_480k_table(tmp_path, base)) == 4  # the 320k run and the baseline only
    history = [{"step": 10_000 * (i + 1), "return_mean": float(i)} for i in range(48)]
    (copy / "eval.json").write_text(json.dumps({"history": history, "catch_rate": 0.75, "return_mean": 47.0,
                                                "env_steps": 480_000}))
    lines = level4_480k_table(tmp_path, base)
    assert lines[0].endswith("| best (step) | good caught, last | mean at 440k-480k |")
    assert lines[2] == "| 320k agent steps | 0 | 19.0 | 27.0 | 31.0 |  |  |  |  | 31.0 (320k) | 69% |  |"
    assert lines[3] == ("| resumed to 480k: `resume=<the 320k run> total_steps=480000` | 0 | 19.0 | 27.0 | 31.0 | 35.0 "
                        "| 39.0 | 43.0 | 47.0 | 47.0 (480k) | 75% | 45.0 |")
    assert lines[4].startswith("| random / at frame skip 2 | | -5.4 / 23.9 |") and len(lines) == 5


def test_the_level5_long_table_puts_the_320k_run_at_the_game_time_of_frame_skip_4(tmp_path):
    """benchmarks/ladder_long.level5_long_table: the 320k agent steps at frame skip 2 in the columns of
    half their agent steps, up to 160k; level 3's recipe's 100k run beside it; the mean from 140k."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import level5_long_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level5_b128shift", 0, [-4.7] * 10, 0.14)
    write("pix84_level5_fs2aux_320k", 0, [0.25 * (i + 1) - 5.0 for i in range(32)], 0.40)
    base = {"level5": {"random": {"return_mean": -4.7}, "expert": {"return_mean": 5.8}},
            "level5_fs2": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 6.1}}}
    lines = level5_long_table(tmp_path, base)
    assert lines[0].endswith("| at 160k | best (step) | good caught, last | mean at 140k-160k |")
    assert lines[2] == ("| level 3's recipe at frame skip 4 (100k agent steps) | 0 | -4.7 | -4.7 | -4.7 | -4.7 | -4.7 "
                        "|  |  |  | -4.7 (10k) | 14% |  |")
    assert lines[3] == ("| frame skip 2 and the aux loss (the arena's preset), 320k agent steps | 0 | -4.0 | -3.0 | -2.0 "
                        "| -1.0 | 0.0 | 1.0 | 2.0 | 3.0 | 3.0 (160k) | 40% | 2.5 |")
    assert lines[4].startswith("| random / scripted expert | | -4.7 / 5.8 |")
    assert lines[5].startswith("| random / at frame skip 2 | | -4.9 / 6.1 |") and len(lines) == 6


def test_a_resumed_job_copies_the_run_it_extends_and_resumes_the_copy(tmp_path, monkeypatch):
    """benchmarks/ladder.run on a job with ``resume_from``: refused in one line while the run it
    extends has no last.pt; then that run's directory is copied and train.py resumes the copy to the
    job's total_steps (the original keeps its files); a copy already at total_steps is skipped."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import ladder

    calls = []
    monkeypatch.setattr(ladder.subprocess, "run", lambda cmd, **kw: calls.append(cmd))
    with pytest.raises(SystemExit, match="pix84_level4_fs2_480k_s0 resumes .* no checkpoints/last.pt; run "
                                         "pix84_level4_fs2_320k_s0 first"):
        ladder.run(["long"], tmp_path, only=["pix84_level4_fs2_480k_s0"])
    origin = tmp_path / "pix84_level4_fs2_320k_s0"
    (origin / "checkpoints").mkdir(parents=True)
    (origin / "checkpoints" / "last.pt").write_bytes(b"weights")
    (origin / "eval.json").write_text(json.dumps({"env_steps": 320_000, "history": []}))
    ladder.run(["long"], tmp_path, only=["pix84_level4_fs2_480k_s0"])
    copy = tmp_path / "pix84_level4_fs2_480k_s0"
    assert (copy / "checkpoints" / "last.pt").read_bytes() == b"weights" and (origin / "checkpoints" / "last.pt").is_file()
    assert calls == [[sys.executable, "train.py", f"resume={copy}", "total_steps=480000", "torch_threads=1",
                      "progress=false", "eval.video=false"]]
    (copy / "eval.json").write_text(json.dumps({"env_steps": 480_000, "history": []}))
    ladder.run(["long"], tmp_path, only=["pix84_level4_fs2_480k_s0"])
    assert len(calls) == 1


def test_the_fs4_nstep_table_sets_the_shorter_returns_between_frame_skip_4_and_2(tmp_path):
    """benchmarks/ladder_long.fs4_nstep_table: the frame-skip-4 runs with 3-, 2- and 1-step returns and
    frame skip 2's run, all in agent steps (the same updates), each with its mean from 60k on."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import fs4_nstep_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level3_b128shift", 1, [1.0] * 10, 0.70)
    write("pix84_level3_fs4_nstep2", 0, [float(i) for i in range(10)], 0.75)
    write("pix84_level3_fs2", 0, [2.0 * i for i in range(10)], 0.85)
    base = {"level3": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 24.0}},
            "level3_fs2": {"random": {"return_mean": -4.9}, "expert": {"return_mean": 22.2}}}
    lines = fs4_nstep_table(tmp_path, base)
    assert lines[0].endswith("| at 100k | best (step) | good caught, last | mean at 60k-100k |")
    assert lines[2] == "| frame skip 4, 3-step returns, 12 frames (the preset before) | 1 | 1.0 | 1.0 | 1.0 | 1.0 | 1.0 | 1.0 (10k) | 70% | 1.0 |"
    assert lines[3] == ("| frame skip 4, 2-step returns, 8 frames: `agent.n_step=2` | 0 | 1.0 | 3.0 | 5.0 | 7.0 | 9.0 "
                        "| 9.0 (100k) | 75% | 7.0 |")
    assert lines[4] == ("| frame skip 2, 3-step returns, 6 frames (epsilon over 80k) | 0 | 2.0 | 6.0 | 10.0 | 14.0 | 18.0 "
                        "| 18.0 (100k) | 85% | 14.0 |")  # no 1-step run: no row
    assert lines[5].startswith("| random / scripted expert | | -4.9 / 24.0 |")
    assert lines[6].startswith("| random / at frame skip 2 | | -4.9 / 22.2 |") and len(lines) == 7


def test_the_binding_table_sets_the_kept_band_the_orbs_and_the_relational_runs_under_the_preset(tmp_path):
    """benchmarks/ladder_long.binding_table: the 200k runs' cells at 20k ... 200k and their mean from
    160k on; the 100k orbs run's cells past 100k empty and no mean."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from ladder_long import binding_table

    write = partial(_write_scores, tmp_path)
    write("pix84_level4_fs2_long", 1, [float(i) for i in range(20)], 0.53)
    write("pix84_level4_fs2_keepband", 0, [2.0 * i for i in range(20)], 0.80)
    write("pix84_level4_fs2_orbs", 0, [float(-i) for i in range(10)], 0.70)
    write("pix84_level4_fs2_keepband_rel", 0, [0.5 * i for i in range(10)], 0.60)
    base = {"level4_fs2": {"random": {"return_mean": -5.4}, "expert": {"return_mean": 23.9}}}
    lines = binding_table(tmp_path, base)
    assert lines[0].endswith("| at 160k | at 200k | best (step) | good caught, last | mean at 160k-200k |")
    assert lines[2] == ("| the preset before: the band cropped by the shift | 1 | 1.0 | 3.0 | 5.0 | 7.0 | 9.0 | 11.0 | 15.0 "
                        "| 19.0 | 19.0 (200k) | 53% | 17.0 |")
    assert lines[3].startswith("| the cue band kept out of the shift: `agent.augment_keep_rows=2` (the preset) | 0 | 2.0 | 6.0 |")
    assert lines[3].endswith("| 38.0 | 38.0 (200k) | 80% | 34.0 |")
    assert lines[4].endswith("| 0 | -1.0 | -3.0 | -5.0 | -7.0 | -9.0 |  |  |  | 0.0 (10k) | 70% |  |")
    assert lines[5].startswith("| 100k agent steps, the band kept and a relational torso: ")
    assert lines[5].endswith("| 0 | 0.5 | 1.5 | 2.5 | 3.5 | 4.5 |  |  |  | 4.5 (100k) | 60% |  |")
    assert lines[6].startswith("| random / at frame skip 2 | | -5.4 / 23.9 |") and len(lines) == 7
