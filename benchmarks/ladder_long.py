"""The long-run tables of the goal-ladder benchmark (benchmarks/ladder.py collect): a preset run
past its budget, or at a finer control rate for the same game time, beside its own 100k runs.

* ``long_table``, ``drq_long_table``, ``aux_long_table``: level 2's presets to 200k-250k steps;
* ``frame_skip_table``: level 2's aux preset with a decision every 2 frames instead of 4, its
  evaluations put at the same game time (agent steps x frame skip / 4);
* ``fs2_long_table``: the level-3 or level-4 preset at frame skip 2 for 100k and 200k agent steps;
* ``level4_fs2_table``: level 4's preset at frame skip 4 and 2 for 100k agent steps;
* ``fs2_why_table``: level 3's 100k run at frame skip 2 with one of frame skip 4's settings put back;
* ``level4_run_on_table``: level 4's preset to 320k agent steps beside its 200k runs;
* ``state_long_table``: the state vector's levels 4 and 5 to 300k steps beside their 60k runs;
* ``binding_table``: level 4's preset with the cue band kept out of DrQ's shift, and with the orbs
  drawn by goodness (a diagnostic), beside the preset's runs;
* ``wide_fs2_table``: level 5 or the arena with level 3's recipe at frame skip 4 and level 2's and
  level 4's presets' at 2.

Each is a ``runs_table``: jobs' seeds as rows, evaluations at marks, a late mean, random / expert.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_ablations import baseline_row, finished_or_stopped, score_row, score_row_with_mean, seed_header  # noqa: E402
from ladder_jobs import jobs  # noqa: E402
from ladder_runs import finished  # noqa: E402


def long_table(out: Path, base: dict[str, Any]) -> list[str]:
    """The level-2 preset run 2.5x longer (epsilon over the same 40k steps), beside its 100k runs."""
    marks = (40_000, 80_000, 100_000, 150_000, 200_000, 250_000)
    lines = seed_header("level 2, pixels, the preset (84x84)", marks)
    named = {j.name: j for j in jobs()}
    for r in finished(named["pixabl_level2_res84"], out):
        lines.append(score_row("100k (the preset's runs)", r, marks))
    for r in finished(named["pix84_level2_long"], out):
        lines.append(score_row("250k", r, marks))
    return lines


LONG_MARKS = (50_000, 100_000, 120_000, 140_000, 160_000, 180_000, 200_000)


def drq_long_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2's DrQ preset to 200k steps (epsilon over the same first 40k) beside its 100k runs."""
    lines = seed_header("level 2, pixels, the preset (DrQ's pairing)", LONG_MARKS)
    named = {j.name: j for j in jobs()}
    for name, label in (("pix84_level2_b128shift", "100k (the preset's runs)"), ("pix84_level2_b128shift_long", "200k")):
        for r, stopped in finished_or_stopped(named[name], out):
            lines.append(score_row(label + stopped, r, LONG_MARKS))
    lines.append(baseline_row(base, "level2", len(LONG_MARKS) + 1))
    return lines


def runs_table(out: Path, base: dict[str, Any], first: str, entries: tuple[tuple[str, str, int], ...],
               marks: tuple[int, ...], mean_from: int, rates: tuple[tuple[str, str], ...]) -> list[str]:
    """A per-seed table: for each (job, label, frame skip) of ``entries`` every seed's evaluations at
    ``marks`` (frame skip 0: as logged, in agent steps; 2 or 4: put at the same game time with
    ``at_game_time``) and the mean of its evaluations from ``mean_from`` on; then a random / expert
    row per (baseline key, label) of ``rates``."""
    lines = seed_header(first, marks, f"mean at {mean_from // 1000}k-{marks[-1] // 1000}k")
    named = {j.name: j for j in jobs()}
    for name, label, skip in entries:
        for r, stopped in finished_or_stopped(named[name], out):
            lines.append(score_row_with_mean(label + stopped, at_game_time(r, skip) if skip else r, marks, mean_from))
    lines.extend(baseline_row(base, key, len(marks) + 2, label=label) for key, label in rates)
    return lines


BASE = "random / scripted expert"
AT_FS2 = "random / at frame skip 2"


def aux_long_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 to 200k steps, with the auxiliary state loss (the preset's) and without it (DrQ's
    pairing alone), and at frame skip 2 (200k agent steps and updates in half the frames), each run
    with the mean of its evaluations from 160k on."""
    return runs_table(out, base, "level 2, pixels, 200k steps", (
        ("pix84_level2_b128shift_long", "DrQ's pairing, no aux loss", 0),
        ("pix84_level2_aux1_long", "with the aux loss (the preset at frame skip 4)", 0),
        ("pix84_level2_aux1_eps20k_long", "the aux loss, epsilon over 20k: `agent.exploration_fraction=0.1`", 0),
        ("pix84_level2_aux1_fs2", "the aux loss at frame skip 2 (the same updates, half the game time)", 0)),
        LONG_MARKS, 160_000, (("level2", BASE),))


def at_game_time(r: dict[str, Any], frame_skip: int) -> dict[str, Any]:
    """A run whose evaluation steps count agent steps at ``frame_skip``, re-counted in steps at
    frame skip 4 (the presets'): step x frame_skip / 4, the same number of frames of game time."""
    return {**r, "history": [{**h, "step": h["step"] * frame_skip // 4} for h in r["history"]]}


def frame_skip_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2's aux preset at frame skip 4 (its 100k runs) and at frame skip 2 (200k agent steps,
    epsilon over the same 40k x 4 frames), every evaluation at the same game time, each run's mean
    of its evaluations from 60k (x 4 frames) on; random and the expert at each control rate."""
    return runs_table(out, base, "level 2, pixels, the aux preset, game time in steps of 4 frames", (
        ("pix84_level2_aux1", "frame skip 4 (the preset before, 100k agent steps)", 4),
        ("pix84_level2_aux1_fs2", "frame skip 2 (the preset now, 200k agent steps)", 2)),
        (20_000, 40_000, 60_000, 80_000, 100_000), 60_000, (("level2", BASE), ("level2_fs2", AT_FS2)))


def fs2_long_table(out: Path, base: dict[str, Any], row: str) -> list[str]:
    """Level 3's or level 4's preset at frame skip 2 in agent steps: 100k (epsilon over 80k, half the
    preset's game time) and 200k (the preset's game time, epsilon over the same 80k: its first 100k
    steps are the 100k run's), each run's mean of its evaluations from 160k on."""
    return runs_table(out, base, f"{row[:-1]} {row[-1]}, pixels, frame skip 2, agent steps", (
        (f"pix84_{row}_fs2", "100k agent steps (half the preset's game time)", 0),
        (f"pix84_{row}_fs2_long", "200k agent steps (the preset's game time)", 0)),
        LONG_MARKS, 160_000, ((row, BASE + " at frame skip 4"), (f"{row}_fs2", AT_FS2)))


def level4_fs2_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 4's preset (DrQ's pairing and the aux loss) at frame skip 4 and 2, 100k agent steps each
    (the same updates; frame skip 2 is half the game time), each run's mean from 60k on."""
    return runs_table(out, base, "level 4, pixels, the preset, agent steps", (
        ("pix84_level4_aux1", "frame skip 4 (the preset, 100k agent steps)", 0),
        ("pix84_level4_fs2", "frame skip 2, epsilon over 80k: `preprocess.frame_skip=2 agent.exploration_fraction=0.8`", 0)),
        (20_000, 40_000, 60_000, 80_000, 100_000), 60_000, (("level4", BASE), ("level4_fs2", AT_FS2)))


def fs2_why_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 3 at frame skip 2, 100k agent steps, beside its runs with one setting as frame skip 4 has
    it (group ``fs2why``: epsilon's schedule in agent steps; in frames, the discount's horizon, the
    stack's span, the n-step return's and the target's interval), each run's mean from 60k on."""
    named = {j.name: j for j in jobs()}
    variants = tuple((j.name, f"{j.extra['what']}: `{j.extra['change']}`", 0) for j in named.values() if j.group == "fs2why")
    return runs_table(out, base, "level 3, pixels, frame skip 2, 100k agent steps", (
        ("pix84_level3_fs2", "frame skip 2, epsilon over 80k (pix84_level3_fs2)", 0), *variants),
        (20_000, 40_000, 60_000, 80_000, 100_000), 60_000, (("level3_fs2", AT_FS2),))


def fs4_nstep_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 3 at frame skip 4 (100k agent steps, the preset before) with 3-, 2- and 1-step returns
    (12, 8, 4 frames) beside frame skip 2's 100k agent steps (3 steps, 6 frames): the same number of
    updates; each run's mean from 60k on."""
    return runs_table(out, base, "level 3, pixels, 100k agent steps", (
        ("pix84_level3_b128shift", "frame skip 4, 3-step returns, 12 frames (the preset before)", 0),
        ("pix84_level3_fs4_nstep2", "frame skip 4, 2-step returns, 8 frames: `agent.n_step=2`", 0),
        ("pix84_level3_fs4_nstep1", "frame skip 4, 1-step returns, 4 frames: `agent.n_step=1`", 0),
        ("pix84_level3_fs2", "frame skip 2, 3-step returns, 6 frames (epsilon over 80k)", 0)),
        (20_000, 40_000, 60_000, 80_000, 100_000), 60_000, (("level3", BASE), ("level3_fs2", AT_FS2)))


def level4_run_on_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 4's preset (frame skip 2) run on to 320k agent steps, epsilon over the same 80k (its
    first 200k steps are the 200k run's), beside the preset's 200k runs; the mean from 280k on."""
    return runs_table(out, base, "level 4, pixels, the preset, agent steps", (
        ("pix84_level4_fs2_long", "200k agent steps (the preset before the kept band)", 0),
        ("pix84_level4_fs2_320k", "320k agent steps: `total_steps=320000 agent.exploration_fraction=0.25`", 0)),
        (100_000, 160_000, 200_000, 240_000, 280_000, 320_000), 280_000, (("level4_fs2", AT_FS2),))


def level4_480k_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 4's 320k run resumed to 480k agent steps (the same network and replay memory) beside the
    320k run; the 480k run's mean from 440k on."""
    return runs_table(out, base, "level 4, pixels, the preset run on, agent steps", (
        ("pix84_level4_fs2_320k", "320k agent steps", 0),
        ("pix84_level4_fs2_480k", "resumed to 480k: `resume=<the 320k run> total_steps=480000`", 0)),
        (200_000, 280_000, 320_000, 360_000, 400_000, 440_000, 480_000), 440_000, (("level4_fs2", AT_FS2),))


def binding_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 4's preset before the kept band (frame skip 2, 200k agent steps) beside the same with the
    top 2 rows (the cue band) left out of DrQ's shift (the preset since), and its first 100k steps with each orb drawn in the colour
    of its goodness (``show_goal_cue=orbs``: no band to bind to the orbs), and with the band kept and a
    relational torso (``model=relational_small_cnn``); the mean from 160k on."""
    return runs_table(out, base, "level 4, pixels, agent steps", (
        ("pix84_level4_fs2_long", "the preset before: the band cropped by the shift", 0),
        ("pix84_level4_fs2_keepband", "the cue band kept out of the shift: `agent.augment_keep_rows=2` (the preset)", 0),
        ("pix84_level4_fs2_orbs", "100k agent steps, the orbs drawn by goodness: "
                                  "`env.kwargs.level.show_goal_cue=orbs` (not the game)", 0),
        ("pix84_level4_fs2_keepband_rel", "100k agent steps, the band kept and a relational torso: "
                                          "`agent.augment_keep_rows=2 model=relational_small_cnn`", 0)),
        (20_000, 40_000, 60_000, 80_000, 100_000, 120_000, 160_000, 200_000), 160_000, (("level4_fs2", AT_FS2),))


def level5_long_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 5 with level 3's recipe at frame skip 4 (100k agent steps) and with the arena's preset's
    recipe (frame skip 2, the aux loss) for 320k agent steps (160k steps of 4 frames), every evaluation
    at the same game time, the mean from 140k (x 4 frames) on; random and the expert at each rate."""
    return runs_table(out, base, "level5, pixels, game time in steps of 4 frames", (
        ("pix84_level5_b128shift", "level 3's recipe at frame skip 4 (100k agent steps)", 4),
        ("pix84_level5_fs2aux_320k", "frame skip 2 and the aux loss (the arena's preset), 320k agent steps", 2)),
        (20_000, 40_000, 60_000, 80_000, 100_000, 120_000, 140_000, 160_000), 140_000,
        (("level5", BASE), ("level5_fs2", AT_FS2)))


def wide_fs2_table(out: Path, base: dict[str, Any], row: str) -> list[str]:
    """Level 5 or the arena with level 3's recipe at frame skip 4 (100k agent steps) and with the recipe
    of the presets of levels 2 and 4 (frame skip 2, 200k agent steps: the same game time; the aux
    loss), every evaluation at the same game time, each run's mean from 60k (x 4 frames) on; random
    and the expert at each control rate."""
    return runs_table(out, base, f"{row}, pixels, game time in steps of 4 frames", (
        (f"pix84_{row}_b128shift", "level 3's recipe at frame skip 4 (100k agent steps)", 4),
        (f"pix84_{row}_fs2aux", "frame skip 2 (200k agent steps) and the aux loss (level 2's and 4's presets)", 2)),
        (20_000, 40_000, 60_000, 80_000, 100_000), 60_000, ((row, BASE), (f"{row}_fs2", AT_FS2)))


def state_long_table(out: Path, base: dict[str, Any], row: str) -> list[str]:
    """Level 4 or 5 from the state vector (twice the replay ratio, the game score) for 60k steps and
    run on to 300k (epsilon over the same first 6k: its first 60k steps are the 60k run's), and level
    4 at frame skip 2 for 300k agent steps; each run's mean from 250k on."""
    fs2 = ((f"state2long_{row}_fs2", "300k agent steps at frame skip 2: `preprocess.frame_skip=2 "
                                     "agent.exploration_fraction=0.04`", 0),) if row == "level4" else ()
    return runs_table(out, base, f"{row}, state vector, train_freq 2, agent steps", (
        (f"state2_{row}", "60k steps", 0),
        (f"state2long_{row}", "300k steps: `total_steps=300000 agent.exploration_fraction=0.02`", 0), *fs2),
        (20_000, 60_000, 100_000, 150_000, 200_000, 250_000, 300_000), 250_000,
        ((row, BASE), *(((f"{row}_fs2", AT_FS2),) if fs2 else ())))
