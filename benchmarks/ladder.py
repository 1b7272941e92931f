"""The goal ladder, learned: DQN on levels 1-5 and a 2x arena, beside random and a scripted expert.

    python benchmarks/ladder.py run [--group pixels state cue curriculum reward] [--out outputs/ladder] [--no-collect]
    python benchmarks/ladder.py collect [--out outputs/ladder]

``run`` trains every job of ``benchmarks/ladder_jobs.py`` one at a time (one core each,
``torch_threads=1``) and skips a run directory that already holds ``eval.json``, so finished
runs are collected, never rerun.  ``collect`` reads the run directories, evaluates the random
agent and the scripted expert (``orbcatch.envs.expert``) on the same evaluation episodes
(``eval.seed``, ``eval.episodes``, the run's frame skip), runs ``evaluate.py`` for the goal-cue
test (level 4 with the band hidden, wrong or frozen, also paired over 50 episodes:
``benchmarks/ladder_cue.py``) and for the curriculum runs on level 5,
and writes ``ladder_tables.md`` and the learning-curve picture ``docs/images/ladder_curves.png``.
Cells are the median and [min, max] over the seeds that finished (``n`` says how many).

``collect`` also keeps a record (``--record``, docs/data/ladder_record.json, in git): each
finished run's ``eval.json`` and each checkpoint evaluation it read.  A run directory that is gone
is read from the record; one that is there replaces its entry.  So the tables and the curves do not
shrink when ``outputs/`` is lost, and a reproduction (``run`` trains what ``--out`` lacks) writes
its own figures over the record's; ``--record ''`` reads the run directories only.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_ablations import (  # noqa: E402
    ablation_table,
    aux_table,
    baseline_row,
    drq_table,
    level5_diag_table,
    pixel_ablation_table,
    pixel_replay_table,
    reward_table,
    state_diag_table,
)
from ladder_cue import band_contrast, cue_table, cue_training_table, paired_cue_table, run_on_paired_table  # noqa: E402
from ladder_jobs import LEVEL5, ROOT, ROWS, Job, jobs  # noqa: E402
from ladder_long import (  # noqa: E402
    aux_long_table,
    binding_table,
    drq_long_table,
    frame_skip_table,
    fs2_long_table,
    fs2_why_table,
    fs4_nstep_table,
    level4_480k_table,
    level4_fs2_table,
    level4_run_on_table,
    level5_long_table,
    long_table,
    state_long_table,
    wide_fs2_table,
)
from ladder_runs import (  # noqa: E402
    PROJECT,
    bad_catches,
    cell,
    complete,
    compose,
    evaluate,
    finished,
    load,
    save_record,
    use_record,
)


def run(groups: list[str], out: Path, only: list[str] | None = None) -> None:
    """Train the missing runs of ``groups`` (or exactly the run names ``only``, in that order)."""
    todo = [(job, seed) for job in jobs() if job.group in groups for seed in job.seeds]
    if only:
        named = {f"{job.name}_s{seed}": (job, seed) for job, seed in todo}
        unknown = sorted(set(only) - set(named))
        if unknown:
            raise SystemExit(f"error: unknown run name(s) {unknown}; allowed: {sorted(named)}")
        todo = [named[name] for name in only]
    for job, seed in todo:
        run_dir, source = job.run_dir(out, seed), job.extra.get("resume_from")
        if complete(job, load(run_dir / "eval.json")):
            continue
        if source and not run_dir.exists():  # a run resumed further: its own copy of the run it extends
            origin = out / f"{source}_s{seed}"
            if not (origin / "checkpoints" / "last.pt").is_file():
                raise SystemExit(f"error: {job.name}_s{seed} resumes {origin}, which has no checkpoints/last.pt; "
                                 f"run {source}_s{seed} first")
            shutil.copytree(origin, run_dir)
        log = out / f"{job.name}_s{seed}.log"
        print(f"{time.strftime('%H:%M:%S')} running {job.name} seed {seed} (log {log})", flush=True)
        with open(log, "w") as fh:
            subprocess.run([sys.executable, *job.command(out, seed)], cwd=PROJECT["root"], stdout=fh,
                           stderr=subprocess.STDOUT, check=False)


def baselines(out: Path) -> dict[str, Any]:
    """Random agent and scripted expert per row, on the evaluation episodes of the pixel runs: one
    entry per ``baseline_key``, and for a row at frame skip 2 also the row at frame skip 4 (the
    presets' rate before, which its older tables read)."""
    from omegaconf import OmegaConf

    from orbcatch.envs.expert import evaluate_policy

    cache = out / "baselines.json"
    cached = load(cache) or {}
    wanted: dict[str, tuple[str, ...]] = {}
    for job in jobs():
        key = baseline_key(job)
        if job.group in ("pixels", "ablation", "level5diag") or key.endswith("_fs2"):
            wanted.setdefault(key, job.overrides)
        if key.endswith("_fs2"):
            at4 = tuple(o for o in job.overrides if not o.startswith("preprocess.frame_skip="))
            wanted.setdefault(job.row, (*at4, "preprocess.frame_skip=4"))
    for key, overrides in wanted.items():
        if key in cached:
            continue
        cfg = compose(overrides)
        level = OmegaConf.to_container(cfg.env.kwargs.level, resolve=True)
        args = dict(level=level, episodes=int(cfg.eval.episodes), seed=int(cfg.eval.seed),
                    frame_skip=int(cfg.preprocess.frame_skip), max_episode_steps=int(cfg.env.max_episode_steps))
        cached[key] = {name: evaluate_policy(name, **args) for name in ("random", "expert", "expert_cue")}
    cache.write_text(json.dumps(cached, indent=1))
    return cached


def baseline_key(job: Job) -> str:
    """The key of ``job``'s random agent and expert in ``baselines()``: its row (``<row>_fs2`` at a
    decision every 2 frames, the baselines at that control rate), or its own name for the groups
    whose jobs change the level (the ablation, level 5's diagnostics)."""
    if job.group in ("ablation", "level5diag"):
        return job.name
    return job.row + ("_fs2" if "preprocess.frame_skip=2" in job.overrides else "")


def ladder_table(out: Path, base: dict[str, Any], group: str, also: dict[str, str] | None = None) -> list[str]:
    """One row per level of ``group``'s runs (``also``: {row: job name} for rows run under another name);
    under the table, for a level whose goal flips (the expert there reads the clock, which no
    observation shows), the score against the expert that follows only the goal shown now."""
    named, notes = {j.name: j for j in jobs()}, []
    by_row = {j.row: j for j in jobs() if j.group == group} | {row: named[n] for row, n in (also or {}).items()}
    lines = ["| level | n | DQN game score | good caught | bad caught / ep. | env steps | wall-clock "
             "| random | expert | DQN / expert | (DQN - random) / (expert - random) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in (r for r in ROWS if r in by_row):
        runs, b = finished(by_row[row], out), base.get(baseline_key(by_row[row]), {})
        scores = [r["return_mean"] for r in runs]
        rnd, exp = b.get("random", {}).get("return_mean"), b.get("expert", {}).get("return_mean")
        frac = [s / exp for s in scores] if exp else []
        norm = [(s - rnd) / (exp - rnd) for s in scores] if exp is not None and rnd is not None else []
        bad = [bad_catches(r) / r["episodes"] for r in runs]
        lines.append(
            f"| {row} | {len(runs)} | {cell(scores)} | {cell([100 * r['catch_rate'] for r in runs], '{:.0f}%')} "
            f"| {cell(bad, '{:.2f}')} | {cell([r['env_steps'] for r in runs], '{:,.0f}')} "
            f"| {cell([r['wall_seconds'] / 60 for r in runs], '{:.1f} min')} "
            f"| {rnd if rnd is None else f'{rnd:.1f}'} | {exp if exp is None else f'{exp:.1f}'} "
            f"| {cell(frac, '{:.2f}')} | {cell(norm, '{:.2f}')} |")
        cue = b.get("expert_cue", {}).get("return_mean")
        if scores and cue is not None and exp is not None and rnd is not None and abs(cue - exp) > 0.05:
            notes.append(f"*{row}*: the expert that follows only the goal the band shows now (`expert_cue`; the "
                         f"expert also foresees the flips from the clock) scores {cue:.1f}; (DQN - random) / "
                         f"(expert_cue - random) = {cell([(s - rnd) / (cue - rnd) for s in scores], '{:.2f}')}.")
    return [*lines, *(["", *notes] if notes else [])]


def curriculum_table(out: Path) -> list[str]:
    lines = ["| run | seed | final level | game score on level 5 | good caught | first eval on level 5 (step) "
             "| wall-clock |", "|---|---|---|---|---|---|---|"]
    for job in (j for j in jobs() if j.group == "curriculum"):
        for r in finished(job, out):
            res = evaluate(r["run_dir"], out / "cur_evals" / f"{job.name}_s{r['seed']}", [LEVEL5])
            on5 = [h["step"] for h in r["history"] if h.get("level") == 5]
            last = r["history"][-1].get("level") if r["history"] else None
            score = f"{res['return_mean']:.1f} | {100 * res['catch_rate']:.0f}%" if res else "? | ?"
            lines.append(f"| {job.note} | {r['seed']} | {last} | {score} | {on5[0] if on5 else 'never'} "
                         f"| {r['wall_seconds'] / 60:.1f} min |")
    return lines


def curves(out: Path, base: dict[str, Any], path: Path) -> list[str]:
    """docs/images/ladder_curves.png: every finished run's evaluations, a panel per row; returns the
    legend's labels (each group once, whichever of its seeds were run)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=False)
    by = {(j.group, j.row): j for j in jobs()}
    extra = [j for j in jobs() if j.group in ("drq_wide", "aux") or (j.name.endswith("_long") and j.group != "pixels")
             # level 4's preset before the aux loss, before frame skip 2 and before the kept band, level 2's
             # before frame skip 2
             or j.name in ("pix84_level4_b128shift", "pix84_level4_aux1", "pix84_level4_fs2_long", "pix84_level2_aux1")
             or (j.group == "reward" and j.name.startswith("rew_pix"))]
    drawn = [(job, runs) for job in extra if (runs := finished(job, out))]
    notes = list(dict.fromkeys(job.note for job, _ in drawn))
    colours = {note: f"C{2 + i % 8}" for i, note in enumerate(notes)}  # one colour per legend label, in every panel
    for ax, row in zip(axes.ravel(), ROWS, strict=True):
        for group, style, colour in (("pixels", "-o", "C0"), ("state", "--", "C1")):
            for i, r in enumerate(finished(by[(group, row)], out)):  # one legend entry per group
                h = r["history"]
                ax.plot([e["step"] for e in h], [e["return_mean"] for e in h], style, ms=3, color=colour,
                        label=f"DQN from {group}" if i == 0 else None)
        for job, runs in drawn:
            if job.row != row:
                continue
            for i, r in enumerate(runs):
                h = r["history"]
                ax.plot([e["step"] for e in h], [e["return_mean"] for e in h], "-", color=colours[job.note],
                        label=f"DQN from {job.note}" if i == 0 else None)
        b = base.get(baseline_key(by[("pixels", row)]))  # at the pixel row's control rate
        for name, colour in (("expert", "green"), ("random", "red")):
            if b:
                ax.axhline(b[name]["return_mean"], color=colour, ls=":", label=name)
        ax.set_title(row)
        ax.set_xlabel("agent steps")
        ax.set_ylabel("game score (10 eval episodes)")
    handles = {label: h for ax in axes.ravel() for h, label in zip(*ax.get_legend_handles_labels(), strict=True)}
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=3, fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80, bbox_inches="tight")  # the whole legend, however long its labels
    plt.close(fig)
    return list(handles)


def recipe_table(out: Path, base: dict[str, Any], row: str, variants: tuple[tuple[str, str], ...]) -> list[str]:
    """One level from pixels, a recipe per line (``variants``: (job name, what it is)): the periodic
    evaluations' game score / good caught at 20k ... 100k steps and the final one."""
    named, steps = {j.name: j for j in jobs()}, (20_000, 40_000, 60_000, 80_000, 100_000)
    lines = [f"| {row}, pixels | seed | " + " | ".join(f"at {s // 1000}k" for s in steps) + " | final (step) |",
             "|---|---|" + "---|" * len(steps) + "---|"]
    for name, what in variants:
        for r in finished(named[name], out):
            at = {h["step"]: h for h in r["history"]}
            cells = [f"{at[s]['return_mean']:.1f} / {100 * at[s]['catch_rate']:.0f}%" if s in at else "" for s in steps]
            lines.append(f"| {what} | {r['seed']} | " + " | ".join(cells) +
                         f" | {r['return_mean']:.1f} / {100 * r['catch_rate']:.0f}% ({r['env_steps'] // 1000}k) |")
    lines.append(baseline_row(base, row, len(steps)))
    return lines


LEVEL3_RECIPES = (
    ("pix_level3", "64x64, `reward=potential`, epsilon over 8k (the preset before)"),
    ("pix84_level3", "84x84, `reward=sparse`, epsilon over 40k, batches of 32 (the preset before DrQ)"),
    ("pix84_level3_b128shift", "DrQ's pairing: `agent.batch_size=128 agent.augment=random_shift` (the preset at frame skip 4)"),
    ("pix84_level3_aux1", "the preset with the auxiliary state loss: `agent.aux_state_weight=1.0`"),
    ("pix84_level3_eps20k", "the preset with epsilon over 20k steps: `agent.exploration_fraction=0.2`"),
    ("pix84_level3_fs2", "frame skip 2, epsilon over 80k: `preprocess.frame_skip=2 agent.exploration_fraction=0.8` "
                         "(agent steps: 100k is 50k steps of game time)"))
DRQ = "84x84, `reward=sparse`, 100k steps, epsilon over 40k, DrQ's pairing (level 3's recipe)"
WIDE_RECIPES = {row: ((f"pix_{row}", "64x64, `reward=potential` (the preset)"), (f"pix84_{row}_b128shift", DRQ))
                for row in ("level5", "arena2x")}
WIDE_RECIPES["arena2x"] += (("pix84x168_arena2x_b128shift", "the same in 84x168 frames (square pixels)"),)


def collect(out: Path, images: Path) -> str:
    base = baselines(out)
    text = ["## Pixels", *ladder_table(out, base, "pixels"), "", "## State vector (MLP)",
            *ladder_table(out, base, "state"), "",
            "## State vector, twice the replay ratio (train_freq 2, reward=sparse, 60k steps)",
            *ladder_table(out, base, "state2", also={"level2": "diag_state_level2_freq2"}), "",
            "## Goal cue (level 4)", *cue_table(out), "",
            "## Goal cue, paired (level 4, pixels, DrQ's pairing, 50 episodes)", *paired_cue_table(out), "",
            "## Goal cue, paired, with the aux loss (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_aux1"), "",
            "## Trained with and without the goal (level 4, state vector)", *cue_training_table(out), "",
            "## Ablation (level 2, pixels)", *ablation_table(out, base), "",
            "## Why pixels lag on level 2: one change each, 100,000 steps", *pixel_ablation_table(out, base), "",
            "## Level 2's preset for longer", *long_table(out, base), "",
            "## What speeds the multi-orb levels up (level 2, state vector)", *state_diag_table(out, base), "",
            "## More replay per env step from pixels (level 2)", *pixel_replay_table(out, base), "",
            "## DrQ's pairing to 100k steps (level 2, pixels)", *drq_table(out, base), "",
            "## DrQ's level-2 preset to 200k steps", *drq_long_table(out, base), "",
            "## An auxiliary loss that predicts the state vector (level 2, pixels)", *aux_table(out, base), "",
            "## The aux preset of level 2 to 200k steps", *aux_long_table(out, base), "",
            "## The aux preset of level 2 at frame skip 2, the same game time", *frame_skip_table(out, base), "",
            "## Level 3 with level 2's 84x84 recipe", *recipe_table(out, base, "level3", LEVEL3_RECIPES), "",
            "## Level 3 at frame skip 2", *fs2_long_table(out, base, "level3"), "",
            "## What in frame skip 2 lifts level 3: one setting of frame skip 4 put back", *fs2_why_table(out, base), "",
            "## Level 3 at frame skip 4 with shorter returns", *fs4_nstep_table(out, base), "",
            "## Level 4 at frame skip 2", *level4_fs2_table(out, base), "",
            "## Goal cue, paired, at frame skip 2 (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_fs2"), "",
            "## Level 4 at frame skip 2 for the preset's game time", *fs2_long_table(out, base, "level4"), "",
            "## Goal cue, paired, at frame skip 2, 200k agent steps (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_fs2_long"), "",
            "## Level 4's preset run on to 320k agent steps", *level4_run_on_table(out, base), "",
            "## Goal cue, paired, at frame skip 2, 320k agent steps (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_fs2_320k"), "",
            "## Level 4's preset run on to 480k agent steps", *level4_480k_table(out, base), "",
            "## Goal cue, paired, at frame skip 2, 480k agent steps (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_fs2_480k"), "",
            "## Level 4's run on, checkpoint by checkpoint, on the paired episodes (seed 0, band shown)",
            *run_on_paired_table(out), "",
            "## Level 4: the cue band kept out of the shift, and the orbs drawn by goodness", *binding_table(out, base), "",
            "## Goal cue, paired, the cue band kept out of the shift (level 4, pixels, 50 episodes)",
            *paired_cue_table(out, job="pix84_level4_fs2_keepband"), "",
            "## Levels 5 and the 2x arena with level 3's recipe",
            *recipe_table(out, base, "level5", WIDE_RECIPES["level5"]), "",
            *recipe_table(out, base, "arena2x", WIDE_RECIPES["arena2x"]), "",
            "## Levels 5 and the 2x arena at frame skip 2 with the aux loss, the same game time",
            *wide_fs2_table(out, base, "level5"), "", *wide_fs2_table(out, base, "arena2x"), "",
            "## Level 5 with the arena's preset to 320k agent steps, the same game time", *level5_long_table(out, base), "",
            "## Levels 4 and 5 from the state vector to 300k steps", *state_long_table(out, base, "level4"), "",
            *state_long_table(out, base, "level5"), "",
            "## Why level 5 is not learned: one of its three changes taken back (state vector)",
            *level5_diag_table(out, base), "",
            "## Reward: potential shaping vs the sparse game score", *reward_table(out, base), "",
            "## Curriculum vs scratch (state vector, evaluated on level 5)", *curriculum_table(out), "",
            "## The cue band in small frames", *band_contrast()]
    curves(out, base, images / "ladder_curves.png")
    (out / "ladder_tables.md").write_text("\n".join(text) + "\n")
    return "\n".join(text)


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("command", choices=["run", "collect"])
    p.add_argument("--out", type=Path, default=ROOT / "outputs" / "ladder")
    p.add_argument("--group", nargs="*", default=["pixels", "state", "cue", "curriculum", "reward"])
    p.add_argument("--images", type=Path, default=ROOT / "docs" / "images")
    p.add_argument("--root", type=Path, default=ROOT,
                   help="the project checkout whose train.py and evaluate.py to run (checkpoints name its modules)")
    p.add_argument("--only", nargs="*", help="run names (e.g. pix_level2_s0), trained in this order")
    p.add_argument("--record", default=str(ROOT / "docs" / "data" / "ladder_record.json"),
                   help="collect: read and extend this record of finished runs and evaluations ('' for none)")
    p.add_argument("--no-collect", action="store_true",
                   help="run: stop after training (collect's evaluations take minutes; run collect once at the end)")
    args = p.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    PROJECT["root"] = args.root.resolve()
    if args.command == "run":
        run(args.group, args.out.resolve(), args.only)
        if args.no_collect:
            return
    use_record(Path(args.record) if args.record else None)  # '' (not Path(''), which is '.'): no record
    print(collect(args.out.resolve(), args.images))
    save_record()


if __name__ == "__main__":
    main()
