"""The long-run tables of the goal-ladder benchmark (benchmarks/ladder.py collect): a preset run
past its budget, or at a finer control rate for the same game time, beside its own 100k runs.

* ``long_table``, ``drq_long_table``, ``aux_long_table``: level 2's presets to 200k-250k steps;
* ``frame_skip_table``: level 2's aux preset with a decision every 2 frames instead of 4, its
  evaluations put at the same game time (agent steps x frame skip / 4).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_ablations import baseline_row, finished_or_stopped, score_row, score_row_with_mean, seed_header  # noqa: E402
from ladder_jobs import finished, jobs  # noqa: E402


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


def aux_long_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 to 200k steps, with the auxiliary state loss (the preset's) and without it (DrQ's
    pairing alone), and at frame skip 2 (200k agent steps and updates in half the frames), each run
    with the mean of its evaluations from 160k on."""
    lines = seed_header("level 2, pixels, 200k steps", LONG_MARKS, "mean at 160k-200k")
    named = {j.name: j for j in jobs()}
    for name, label in (("pix84_level2_b128shift_long", "DrQ's pairing, no aux loss"),
                        ("pix84_level2_aux1_long", "with the aux loss (the preset at frame skip 4)"),
                        ("pix84_level2_aux1_eps20k_long", "the aux loss, epsilon over 20k: `agent.exploration_fraction=0.1`"),
                        ("pix84_level2_aux1_fs2", "the aux loss at frame skip 2 (the same updates, half the game time)")):
        for r, stopped in finished_or_stopped(named[name], out):
            lines.append(score_row_with_mean(label + stopped, r, LONG_MARKS, 160_000))
    lines.append(baseline_row(base, "level2", len(LONG_MARKS) + 2))
    return lines


def at_game_time(r: dict[str, Any], frame_skip: int) -> dict[str, Any]:
    """A run whose evaluation steps count agent steps at ``frame_skip``, re-counted in steps at
    frame skip 4 (the presets'): step x frame_skip / 4, the same number of frames of game time."""
    return {**r, "history": [{**h, "step": h["step"] * frame_skip // 4} for h in r["history"]]}


def frame_skip_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2's aux preset at frame skip 4 (its 100k runs) and at frame skip 2 (200k agent steps,
    epsilon over the same 40k x 4 frames), every evaluation at the same game time, each run's mean
    of its evaluations from 60k (x 4 frames) on; random and the expert at each control rate."""
    marks = (20_000, 40_000, 60_000, 80_000, 100_000)
    lines = seed_header("level 2, pixels, the aux preset, game time in steps of 4 frames", marks, "mean at 60k-100k")
    named = {j.name: j for j in jobs()}
    for name, skip, label in (("pix84_level2_aux1", 4, "frame skip 4 (the preset before, 100k agent steps)"),
                              ("pix84_level2_aux1_fs2", 2, "frame skip 2 (the preset now, 200k agent steps)")):
        for r, stopped in finished_or_stopped(named[name], out):
            lines.append(score_row_with_mean(label + stopped, at_game_time(r, skip), marks, 60_000))
    lines.append(baseline_row(base, "level2", len(marks) + 2))
    lines.append(baseline_row(base, "pix84_level2_aux1_fs2", len(marks) + 2, label="random / at frame skip 2"))
    return lines

