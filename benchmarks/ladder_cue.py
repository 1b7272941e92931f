"""The goal-cue test of level 4 (issue 13 item 4): does the agent read the goal from its input?

The tables of ``benchmarks/ladder.py collect`` about the cue band: trained agents evaluated with
the band shown, hidden, always wrong or frozen (``evaluate.py env_set``); the same paired over 50
episodes with the signed-rank test; agents trained with and without the goal; and the band's gray
value in small frames (does a small input hide it?).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ladder_jobs import jobs  # noqa: E402
from ladder_runs import bad_catches, cell, compose, evaluate, finished, load  # noqa: E402

CUE_MODES = {"shown": None, "hidden": "false", "wrong": "wrong", "frozen": "frozen"}


def cue_table(out: Path) -> list[str]:
    """Level 4 agents evaluated with the cue shown, hidden, wrong or frozen (evaluate.py env_set).
    The state vector has no band: its goal entries show the same lie (wrong, frozen)."""
    named = {j.name: j for j in jobs()}
    lines = ["| level-4 agent | cue at evaluation | game score | good caught | bad caught / ep. |",
             "|---|---|---|---|---|"]
    for name, what in (("pix_level4", "pixels, trained seeing the band"),
                       ("pix84_level4", "pixels 84x84 (`reward=sparse`), trained seeing the band"),
                       ("pix84_level4_b128shift", "pixels 84x84, DrQ's pairing, trained seeing the band"),
                       ("pix84_level4_aux1", "pixels 84x84, DrQ's pairing and the aux loss, trained seeing the band"),
                       ("state_level4", "state vector")):
        for r in finished(named[name], out):
            for mode, value in CUE_MODES.items():
                if name.startswith("state") and mode == "hidden":
                    continue
                env_set = [] if value is None else [f"kwargs.level.show_goal_cue={value}"]
                res = evaluate(r["run_dir"], out / "cue_evals" / f"{name}_s{r['seed']}_{mode}", env_set)
                if res:
                    lines.append(f"| {what}, seed {r['seed']} ({res['env_steps']:,} steps) | {mode} | "
                                 f"{res['return_mean']:.1f} | {100 * res['catch_rate']:.0f}% | "
                                 f"{bad_catches(res) / res['episodes']:.2f} |")
    for r in finished(named["pix_level4"], out):
        at = [h for h in r["history"] if h["step"] == 80_000]
        if at:
            lines.append(f"| trained seeing the band, its evaluation at 80,000 steps | shown | "
                         f"{at[0]['return_mean']:.1f} | {100 * at[0]['catch_rate']:.0f}% | |")
    for name in ("pix_level4_nocue", "pix84_level4_b128shift_nocue"):
        for r in finished(named[name], out):
            lines.append(f"| {named[name].note}, seed {r['seed']} ({r['env_steps']:,} steps) | hidden "
                         f"| {r['return_mean']:.1f} | {100 * r['catch_rate']:.0f}% | {bad_catches(r) / r['episodes']:.2f} |")
    return lines


def cue_training_table(out: Path) -> list[str]:
    """Level 4 from the state vector trained with and without its goal entries, 3 seeds each."""
    lines = ["| level-4 agent, 60,000 steps, reward=sparse | seeds | game score | good caught | bad caught / ep. |",
             "|---|---|---|---|---|"]
    for job in (j for j in jobs() if j.group == "cuestate"):
        runs = finished(job, out)
        lines.append(f"| {job.note} | {len(runs)} | {cell([r['return_mean'] for r in runs])} "
                     f"| {cell([100 * r['catch_rate'] for r in runs], '{:.0f}%')} "
                     f"| {cell([bad_catches(r) / r['episodes'] for r in runs], '{:.2f}')} |")
    return lines




def band_contrast(sizes: tuple[int, ...] = (64, 32, 16, 12, 8)) -> list[str]:
    """Gray value of the cue band in the network's input (cv2 INTER_AREA resize of the 84x84
    frame, as gymnasium's ResizeObservation) for each goal colour: does a small frame hide it?"""
    import cv2
    import gymnasium as gym

    import orbcatch  # noqa: F401  (registers the env)

    lines = ["| network input | band gray, colour 0 good | band gray, colour 1 good | background |",
             "|---|---|---|---|"]
    env = gym.make("orbcatch/OrbCatch-v0", level=4).unwrapped
    env.reset(seed=0)
    for size in sizes:
        rows = []
        for goal in (0, 1):
            env.goal = goal
            gray = cv2.cvtColor(env._observation(), cv2.COLOR_RGB2GRAY)
            rows.append(cv2.resize(gray, (size, size), interpolation=cv2.INTER_AREA))
        lines.append(f"| {size}x{size} | {rows[0][0, size // 2]} | {rows[1][0, size // 2]} "
                     f"| {rows[0][size // 2, size // 2]} |")
    return lines


def paired_cue_table(out: Path, job: str = "pix84_level4_b128shift", episodes: int = 50,
                     seed: int = 2_000_000) -> list[str]:
    """One trained agent, the cue altered at evaluation, on the same ``episodes`` seeds (from 2,000,000,
    apart from the 10 of the other tables): mean +- standard error of the game score, and the mean
    of the per-seed differences from ``shown`` with the Wilcoxon signed-rank p-value (scipy, two-sided).

    Each mode starts every episode from the same seed, so the first orbs are the same; an agent that
    ignores the band scores alike in every mode, up to the noise the differences' test measures.
    The twin trained without the band (``<job>_nocue``) plays its own condition, hidden, on the same
    seeds; its differences are from the band-seeing run of the same training seed, shown.
    """
    from omegaconf import OmegaConf

    from orbcatch.envs.expert import evaluate_policy

    named = {j.name: j for j in jobs()}
    lines = [f"| level-4 agent ({episodes} episodes) | cue at evaluation | game score (mean +- s.e.) | good caught "
             "| bad caught / ep. | minus shown, per seed (mean) | signed-rank p |", "|---|---|---|---|---|---|---|"]
    shown_by_seed = {}
    for r in finished(named[job], out):
        shown = None
        for mode, value in CUE_MODES.items():
            env_set = [] if value is None else [f"kwargs.level.show_goal_cue={value}"]
            res = evaluate(r["run_dir"], out / "cue_paired" / f"{job}_s{r['seed']}_{mode}", env_set, episodes, seed)
            if res is None:
                continue
            scores = np.asarray(res["scores"], dtype=float)
            shown = scores if mode == "shown" else shown
            shown_by_seed[r["seed"]] = shown
            lines.append(_paired_row(f"{named[job].note}, seed {r['seed']}", mode, res, scores,
                                     None if mode == "shown" else shown))
    twin = named.get(f"{job}_nocue")
    for r in finished(twin, out) if twin else []:
        res = evaluate(r["run_dir"], out / "cue_paired" / f"{twin.name}_s{r['seed']}_hidden",
                       ["kwargs.level.show_goal_cue=false"], episodes, seed)
        if res is not None:
            lines.append(_paired_row(f"trained without the band, seed {r['seed']}", "hidden", res,
                                     np.asarray(res["scores"], dtype=float), shown_by_seed.get(r["seed"])))
    cfg = compose(named[job].overrides)
    skip = int(cfg.preprocess.frame_skip)  # the policies play at the job's control rate
    cache = out / "cue_paired" / f"baselines_{episodes}_{seed}{'' if skip == 4 else f'_fs{skip}'}.json"
    policies = load(cache)
    if policies is None:
        level = OmegaConf.to_container(cfg.env.kwargs.level, resolve=True)
        policies = {name: evaluate_policy(name, level=level, episodes=episodes, seed=seed, frame_skip=skip,
                                          max_episode_steps=int(cfg.env.max_episode_steps))
                    for name in ("random", "expert", "expert_cue")}
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(json.dumps(policies, indent=1))
    for name, res in policies.items():
        lines.append(f"| {name} (the same seeds) | shown | {_mean_se(np.asarray(res['scores'], dtype=float))} "
                     f"| {100 * res['catch_rate']:.0f}% | {res['bad_catches'] / episodes:.2f} | | |")
    return lines


def run_on_paired_table(out: Path, names: tuple[str, ...] = ("pix84_level4_fs2_long", "pix84_level4_fs2_320k",
                                                             "pix84_level4_fs2_480k"),
                        seed: int = 0, episodes: int = 50, first: int = 2_000_000) -> list[str]:
    """One training seed's checkpoints along a run on (level 4: 200k, 320k, 480k agent steps), each on
    the same ``episodes`` paired episodes with the band shown (paired_cue_table's, read from its
    cache): the score, and its difference from the checkpoint before, per episode, with the
    Wilcoxon signed-rank p-value (two-sided)."""
    from scipy.stats import wilcoxon

    named = {j.name: j for j in jobs()}
    lines = [f"| checkpoint, seed {seed} ({episodes} episodes, band shown) | agent steps | game score (mean +- s.e.) "
             "| minus the one before (mean +- s.e.) | signed-rank p |", "|---|---|---|---|---|"]
    before = None
    for name in names:
        runs = [r for r in finished(named[name], out) if r["seed"] == seed]
        res = evaluate(runs[0]["run_dir"], out / "cue_paired" / f"{name}_s{seed}_shown", [], episodes, first) if runs else None
        if res is None:
            continue
        scores = np.asarray(res["scores"], dtype=float)
        diff = p = ""
        if before is not None:
            diff, p = _mean_se(scores - before), _p(wilcoxon(scores, before).pvalue)
        lines.append(f"| {name} | {res['env_steps']:,} | {_mean_se(scores)} | {diff} | {p} |")
        before = scores
    return lines


def _paired_row(what: str, mode: str, res: dict, scores: np.ndarray, base: np.ndarray | None) -> str:
    """A row of the paired table: ``base`` (the band shown, the same seeds) gives the difference column."""
    from scipy.stats import wilcoxon

    diff = "" if base is None else f"{np.mean(scores - base):+.2f}"
    p = "" if not diff or np.all(scores == base) else _p(wilcoxon(scores, base).pvalue)
    return (f"| {what} ({res['env_steps']:,} steps) | {mode} | {_mean_se(scores)} "
            f"| {100 * res['catch_rate']:.0f}% | {bad_catches(res) / res['episodes']:.2f} | {diff} | {p} |")


def _mean_se(scores: np.ndarray) -> str:
    return f"{scores.mean():.2f} +- {scores.std(ddof=1) / np.sqrt(len(scores)):.2f}"


def _p(p: float) -> str:
    return f"{p:.1e}" if p < 1e-3 else f"{p:.3f}"
