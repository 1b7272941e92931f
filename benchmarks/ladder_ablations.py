"""The ablation tables of the goal-ladder benchmark (benchmarks/ladder.py collect): one change at a
time against the same run, to find out why a level is not learned rather than guess.

* ``ablation_table``: level 2 from pixels at 40k steps, ``reward=potential``: the task, the reward
  and exploration changed one at a time;
* ``pixel_ablation_table``: level 2 from pixels to 100k steps (``reward=sparse``): network
  capacity, random-shift augmentation, frame resolution and replay ratio, each against the first
  100k steps of the 400k run of the 64x64 preset (epsilon falls over the same 40k steps);
* ``reward_table``: potential shaping against the sparse game score, at a few budgets.
"""

from __future__ import annotations

import sys
from pathlib import Path
from statistics import median
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_jobs import jobs  # noqa: E402
from ladder_runs import finished  # noqa: E402

MARKS = (20_000, 40_000, 60_000, 80_000, 100_000)


def ablation_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 from pixels after 40,000 steps, reward=potential: three orbs (an 80k run's evaluation at 40k) vs one change."""
    lines = ["| level 2, pixels, 40,000 steps | game score | good caught | random | expert |",
             "|---|---|---|---|---|"]
    b = base.get("level2", {})
    for r in finished({j.name: j for j in jobs()}["rew_pix_level2_potential"], out):
        for h in (h for h in r["history"] if h["step"] == 40_000):
            lines.append(f"| `reward=potential`, 3 orbs (its 80k run's evaluation at 40k) | {h['return_mean']:.1f} "
                         f"| {100 * h['catch_rate']:.0f}% | {b['random']['return_mean']:.1f} "
                         f"| {b['expert']['return_mean']:.1f} |")
    for job in (j for j in jobs() if j.group == "ablation"):
        b = base.get(job.name, {})
        for r in finished(job, out):
            lines.append(f"| {job.note}: `{job.overrides[-1]}` | {r['return_mean']:.1f} | "
                         f"{100 * r['catch_rate']:.0f}% | {b['random']['return_mean']:.1f} "
                         f"| {b['expert']['return_mean']:.1f} |")
    return lines


def _at_100k(r: dict[str, Any]) -> dict[int, dict[str, Any]] | None:
    h = {e["step"]: e for e in r["history"] if e["step"] <= 100_000}
    return h if 100_000 in h else None


def pixel_ablation_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Game score of the evaluations at ``MARKS``, the best one, wall-clock and training speed, one
    row per run; then the settings run with several seeds, median [min, max] at 100k."""
    lines = ["| level 2, pixels (`reward=sparse`) | seed | " + " | ".join(f"at {m // 1000}k" for m in MARKS)
             + " | best to 100k (step) | good caught at 100k | wall-clock to 100k | train steps/s |",
             "|---|---|" + "---|" * len(MARKS) + "---|---|---|---|"]
    named = {j.name: j for j in jobs()}
    preset = "64x64 (`small_cnn`, train_freq 4; the preset before 84x84)"
    groups = {preset: [*finished(named["pix_level2"], out), *finished(named["pixabl_level2_base"], out)]}
    for j in jobs():
        if j.name.startswith("pixabl_") and j.name != "pixabl_level2_base":
            groups[f"{j.note}: `{j.overrides[-1]}`"] = finished(j, out)
    for label, runs in groups.items():
        for r in runs:
            h = _at_100k(r)
            if h is None:
                continue
            best = max(h.values(), key=lambda e: e["return_mean"])
            cells = " | ".join(f"{h[m]['return_mean']:.1f}" if m in h else "" for m in MARKS)
            last = h[100_000]
            what = label + (" (seed 0: the 400k run's first 100k)"
                            if label == preset and r["seed"] == 0 else "")
            lines.append(f"| {what} | {r['seed']} | {cells} | {best['return_mean']:.1f} ({best['step'] // 1000}k) "
                         f"| {100 * last['catch_rate']:.0f}% | {last['wall_seconds'] / 60:.1f} min "
                         f"| {100_000 / last['train_seconds']:.0f} |")
    exp, rnd = base.get("level2", {}).get("expert", {}), base.get("level2", {}).get("random", {})
    if exp:
        lines.append(f"| random / scripted expert | | {rnd['return_mean']:.1f} / {exp['return_mean']:.1f} "
                     + "| " * (len(MARKS) + 3) + "|")
    several = {label: [h[100_000] for h in map(_at_100k, runs) if h] for label, runs in groups.items()}
    several = {label: ends for label, ends in several.items() if len(ends) > 1}
    if several:
        lines += ["", "| level 2, pixels, at 100k | seeds | game score, median [min, max] "
                      "| good caught, median [min, max] |", "|---|---|---|---|"]
        for label, ends in several.items():
            score = sorted(e["return_mean"] for e in ends)
            caught = sorted(100 * e["catch_rate"] for e in ends)
            lines.append(f"| {label} | {len(ends)} | {median(score):.1f} [{score[0]:.1f}, {score[-1]:.1f}] "
                         f"| {median(caught):.0f}% [{caught[0]:.0f}%, {caught[-1]:.0f}%] |")
    return lines


def reward_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Potential shaping toward the lowest good orb against the sparse game score, same seed and
    settings: the evaluations at a few budgets, the best one and the last."""
    marks = (20_000, 40_000, 60_000, 100_000, 150_000, 200_000, 300_000, 400_000)
    lines = ["| input, level | reward | " + " | ".join(f"at {m // 1000}k" for m in marks) + " | best (step) | expert |",
             "|---|---|" + "---|" * len(marks) + "---|---|"]
    named = {j.name: j for j in jobs()}
    for job in [*(j for j in jobs() if j.group == "reward"), named["pix_level2"]]:
        for r in finished(job, out):
            at = {h["step"]: h["return_mean"] for h in r["history"]}
            best = max(r["history"], key=lambda h: h["return_mean"])
            cells = " | ".join(f"{at[m]:.1f}" if m in at else "" for m in marks)
            exp = base.get(job.row, {}).get("expert", {}).get("return_mean")
            reward = next((f"`{o}`" for o in job.overrides if o.startswith("reward=")),
                          "`reward=sparse` (the level-2 preset's)")
            what = job.note.split(",")[0] if job.note else job.group
            lines.append(f"| {what}, {job.row} | {reward} | {cells} "
                         f"| {best['return_mean']:.1f} ({best['step'] // 1000}k) "
                         f"| {exp if exp is None else f'{exp:.1f}'} |")
    return lines


def score_row(label: str, r: dict[str, Any], marks: tuple[int, ...]) -> str:
    at = {h["step"]: h for h in r["history"]}
    best = max(r["history"], key=lambda h: h["return_mean"])
    cells = " | ".join(f"{at[m]['return_mean']:.1f}" if m in at else "" for m in marks)
    return (f"| {label} | {r['seed']} | {cells} | {best['return_mean']:.1f} ({best['step'] // 1000}k) "
            f"| {100 * r['catch_rate']:.0f}% |")


def baseline_row(base: dict[str, Any], row: str, blanks: int, label: str = "random / scripted expert") -> str:
    """The last row of a level's table: random / scripted expert on the evaluation episodes, then
    ``blanks`` empty cells."""
    b = base.get(row, {})
    return (f"| {label} | | {b.get('random', {}).get('return_mean', float('nan')):.1f} / "
            f"{b.get('expert', {}).get('return_mean', float('nan')):.1f} |" + " |" * blanks)


def seed_header(first: str, marks: tuple[int, ...], extra: str | None = None) -> list[str]:
    """A per-seed table's two header lines: the marks, best and last catch rate (and ``extra``)."""
    more = ("", "") if extra is None else (f" {extra} |", "---|")
    return [f"| {first} | seed | " + " | ".join(f"at {m // 1000}k" for m in marks) + " | best (step) | good caught, last |"
            + more[0], "|---|---|" + "---|" * len(marks) + "---|---|" + more[1]]


def score_row_with_mean(label: str, r: dict[str, Any], marks: tuple[int, ...], start: int) -> str:
    """``score_row`` with one more cell: the mean of the run's evaluations from ``start`` on (blank if none)."""
    late = late_mean(r, start)
    return f"{score_row(label, r, marks)} {'' if late is None else f'{late:.1f}'} |"


def late_mean(r: dict[str, Any], start: int = 30_000) -> float | None:
    """The mean of a run's evaluations from ``start`` on (after epsilon's fall on a 60k-step run),
    steadier than one 10-episode evaluation; None if it has none there."""
    late = [h["return_mean"] for h in r["history"] if h["step"] >= start]
    return sum(late) / len(late) if late else None


def state_diag_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 from the state vector, 60k steps: the preset's agent against one change each
    (group statediag), every evaluation's game score; then each setting's mean over its seeds
    of the evaluations from 30k on (the part of the curve after epsilon's fall)."""
    marks = (10_000, 20_000, 30_000, 40_000, 50_000, 60_000)
    lines, late = seed_header("level 2, state vector, 60k steps", marks), {}
    for job in (j for j in jobs() if j.group == "statediag"):
        label = job.note + (f": `{job.extra['change']}`" if job.extra["change"] else "")
        for r in finished(job, out):
            lines.append(score_row(label, r, marks))
            late.setdefault(label, []).append(late_mean(r))
    exp = base.get("level2", {}).get("expert", {}).get("return_mean")
    lines += ["", "| level 2, state vector | seeds | mean of the evaluations at 30k-60k | each seed's |",
              "|---|---|---|---|"]
    for label, per_seed in late.items():
        means = [m for m in per_seed if m is not None]
        lines.append(f"| {label} | {len(means)} | {sum(means) / len(means):.1f} "
                     f"| {', '.join(f'{m:.1f}' for m in means)} |")
    if exp is not None:
        lines.append(f"| scripted expert | | {exp:.1f} | |")
    return lines


def tb_history(run_dir: Path) -> list[dict[str, Any]]:
    """The evaluations a run logged to TensorBoard: the history of a run stopped before its eval.json."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tb"))
    acc.Reload()
    if "eval/return_mean" not in acc.Tags()["scalars"]:
        return []
    rates = {e.step: e.value for e in acc.Scalars("eval/catch_rate")}
    return [{"step": e.step, "return_mean": e.value, "catch_rate": rates[e.step]} for e in acc.Scalars("eval/return_mean")]


def pixel_replay_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 from pixels: the state vector's two winners (an update every step; batches of 128)
    against the 84x84 preset's three runs before DrQ's pairing, every 10k steps.  A run stopped early (SIGTERM) is read from
    its TensorBoard events and says where it stopped."""
    marks = tuple(range(10_000, 100_001, 10_000))
    lines = seed_header("level 2, pixels, 84x84, `reward=sparse`", marks)
    named = {j.name: j for j in jobs()}
    for r in finished(named["pixabl_level2_res84"], out):
        lines.append(score_row("the preset before DrQ", r, marks))
    for name in ("pix84_level2_freq1", "pix84_level2_batch128"):  # DrQ's pairing: drq_table
        job = named[name]
        for r, stopped in finished_or_stopped(job, out):
            lines.append(score_row(f"{job.note}: `{' '.join(job.overrides[1:])}`{stopped}", r, marks))
    return lines


def finished_or_stopped(job: Any, out: Path) -> list[tuple[dict[str, Any], str]]:
    """Each seed's finished run (eval.json, or the record's copy) with an empty label suffix, else
    the evaluations a run stopped early (SIGTERM, no eval.json) logged to TensorBoard, with the
    suffix " (stopped after <N>k)" for its table row."""
    done = {r["seed"]: r for r in finished(job, out)}
    runs = []
    for seed in job.seeds:
        run_dir = job.run_dir(out, seed)
        if seed in done:
            runs.append((done[seed], ""))
        elif (history := tb_history(run_dir) if (run_dir / "tb").is_dir() else []):
            runs.append(({"seed": seed, "history": history, "catch_rate": history[-1]["catch_rate"]},
                         f" (stopped after {history[-1]['step'] // 1000}k)"))
    return runs


def drq_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 from pixels to 100k steps: DrQ's pairing (random shifts, batches of 128) against the
    preset's three runs (batches of 32, no shifts), every 20k steps, with each run's wall-clock."""
    marks = (20_000, 40_000, 60_000, 80_000, 100_000)
    lines = seed_header("level 2, pixels, 84x84, `reward=sparse`, 100k steps", marks, "wall-clock")
    named = {j.name: j for j in jobs()}
    for name, label in (("pixabl_level2_res84", "the preset before DrQ (batches of 32, no shifts)"),
                        ("pix84_level2_b128shift", "DrQ: `agent.batch_size=128 agent.augment=random_shift`")):
        for r in finished(named[name], out):
            lines.append(f"{score_row(label, r, marks)} {r['wall_seconds'] / 60:.1f} min |")
    lines.append(baseline_row(base, "level2", len(marks) + 2))
    return lines


def level5_diag_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 5 from the state vector (state2's agent, 60k steps) against level 5 with one of the
    three things that set it apart from level 4 taken back (group level5diag): each run's final
    score and the mean of its evaluations from 30k on, beside the random agent and the expert on
    the same (changed) level, and that mean's fraction of the way from random to the expert."""
    lines = ["| level 5, state vector, 60k steps | seeds | final, each seed | mean at 30k-60k, each seed "
             "| random | expert | (mean - random) / (expert - random), median |", "|---|---|---|---|---|---|---|"]
    named = {j.name: j for j in jobs()}
    rows = [("level 5 as it is", named["state2_level5"], base.get("level5", {}))]
    rows += [(f"{j.note}: `{j.extra['change']}`", j, base.get(j.name, {})) for j in jobs() if j.group == "level5diag"]
    for label, job, b in rows:
        runs = finished(job, out)
        if not runs or "random" not in b:
            continue
        late = [m for m in map(late_mean, runs) if m is not None]
        rnd, exp = b["random"]["return_mean"], b["expert"]["return_mean"]
        finals = ", ".join(f"{r['return_mean']:.1f}" for r in runs)
        fraction = median((m - rnd) / (exp - rnd) for m in late)
        lines.append(f"| {label} | {len(runs)} | {finals} | {', '.join(f'{m:.1f}' for m in late)} "
                     f"| {rnd:.1f} | {exp:.1f} | {fraction:.2f} |")
    return lines


def aux_table(out: Path, base: dict[str, Any]) -> list[str]:
    """Level 2 from pixels, 100k steps: the preset against the preset with the auxiliary state loss
    (lambda 1; lambda 3, the Nature CNN, an update every 2 steps and epsilon over 20k in group aux), every 20k steps, and each run's mean of its evaluations from 60k on.  The preset's
    rows are the first 100k steps of its 200k runs (the same seed and schedule: the 100k runs,
    evaluation for evaluation, whose own run directories are gone)."""
    marks = (20_000, 40_000, 60_000, 80_000, 100_000)
    lines = seed_header("level 2, pixels, 100k steps", marks, "mean at 60k-100k")
    named = {j.name: j for j in jobs()}
    for name, label in (("pix84_level2_b128shift_long", "the preset (DrQ's pairing; its 200k runs' first 100k)"),
                        ("pix84_level2_aux1", "with the auxiliary state loss: `agent.aux_state_weight=1.0`"),
                        ("pix84_level2_aux3", "its weight tripled: `agent.aux_state_weight=3.0`"),
                        ("pix84_level2_aux1_nature", "with the Nature CNN: `model=nature_cnn`"),
                        ("pix84_level2_aux1_freq2", "an update every 2 env steps: `agent.train_freq=2`"),
                        ("pix84_level2_aux1_eps20k", "epsilon over 20k steps: `agent.exploration_fraction=0.2`")):
        for r, stopped in finished_or_stopped(named[name], out):
            history = [h for h in r["history"] if h["step"] <= 100_000]
            cut = {**r, "history": history, "catch_rate": history[-1]["catch_rate"]}
            lines.append(score_row_with_mean(label + stopped, cut, marks, 60_000))
    lines.append(baseline_row(base, "level2", len(marks) + 2))
    return lines
