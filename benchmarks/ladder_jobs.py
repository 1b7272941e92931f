"""The runs of the goal-ladder benchmark (benchmarks/ladder.py): names, train.py overrides, budgets.

Every run is ``python train.py <overrides> seed=S torch_threads=1 progress=false
eval.video=false run_dir=<out>/<name>``; evaluations use the config's protocol (10 greedy
episodes, seeds 1000000...).  The budgets are the measured ones of docs/ladder.md.  Reading
the runs once they finished (and the record of them) is ``ladder_runs.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["torch_threads=1", "progress=false", "eval.video=false", "agent.actor_learner=false"]  # one core per run
# level 2's preset before it took DrQ's pairing (batches of 128, random shifts): every run below that
# was measured with it pins it, so its overrides still compose to what ran (and shifts need frames)
BEFORE_DRQ = ("agent.batch_size=32", "agent.augment=null")
# level 4's preset before it took level 3's recipe (84x84, reward=sparse, epsilon over the first 40k
# of 100k steps, DrQ's pairing): the runs measured with it pin it in the same way
LEVEL4_BEFORE = ("preprocess=gray64_stack4", "reward=potential", "total_steps=150000",
                 "agent.exploration_fraction=0.1", *BEFORE_DRQ)
LEVEL4 = ("experiment=level4", *LEVEL4_BEFORE)
# the presets of levels 2 and 3 set epsilon over the first 40% of the steps from 2026-12-16 (level 2
# 84x84 frames too); the runs made before keep the default, epsilon over the first 10%
EPS_BEFORE = ("agent.exploration_fraction=0.1",)
LEVEL2_64 = ("preprocess=gray64_stack4", *EPS_BEFORE, *BEFORE_DRQ)  # level 2's preset until 84x84 frames
# level 3's recipe (its preset's settings since DrQ's pairing), spelled out for the other levels:
# 84x84 frames, the game score, epsilon over the first 40k of 100k steps, random shifts with batches of 128
RECIPE3 = ("preprocess=gray84_stack4", "reward=sparse", "total_steps=100000", "agent.exploration_fraction=0.4",
           "agent.batch_size=128", "agent.augment=random_shift")
STATE = ["env.kwargs.obs_type=state", "model=mlp", "preprocess=none", "preprocess.frame_skip=4", *BEFORE_DRQ,
         "agent.aux_state_weight=0.0"]  # the aux loss predicts the state from frames: none here
# jobs on levels 2 and 4 run before their presets took the auxiliary state loss (2026-12-24) pin it off
NO_AUX = "agent.aux_state_weight=0.0"
ARENA2X = ["experiment=arena2x"]
# the arena's preset before it took level 2's preset (2026-12-25): 64x64, reward=potential, 40k steps at
# frame skip 4, epsilon over the first 10%, batches of 32 without shifts or the aux loss; every arena job
# that does not set one of these runs with it (_pin_arena), so its overrides still compose to what ran
ARENA2X_BEFORE = (("preprocess=", "preprocess=gray64_stack4"), ("reward=", "reward=potential"),
                  ("total_steps=", "total_steps=40000"), ("preprocess.frame_skip=", "preprocess.frame_skip=4"),
                  ("agent.exploration_fraction=", "agent.exploration_fraction=0.1"), ("agent.batch_size=", "agent.batch_size=32"),
                  ("agent.augment=", "agent.augment=null"), ("agent.aux_state_weight=", "agent.aux_state_weight=0.0"))
LEVEL5 = "kwargs.level={base: 5}"  # evaluate.py env_set: a curriculum checkpoint on level 5


@dataclass(frozen=True)
class Job:
    name: str  # run directory under the output folder, without the seed suffix
    group: str  # pixels | state | cue | curriculum
    row: str  # the table row: level1 ... level5, arena2x
    overrides: tuple[str, ...]
    seeds: tuple[int, ...] = (0,)
    note: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    def run_dir(self, out: Path, seed: int) -> Path:
        return out / f"{self.name}_s{seed}"

    def command(self, out: Path, seed: int) -> list[str]:
        if self.extra.get("resume_from"):  # its run dir is a copy of that run's (ladder.run makes it)
            return ["train.py", f"resume={self.run_dir(out, seed)}", f"total_steps={self.total_steps}",
                    *(o for o in COMMON if not o.startswith("agent."))]
        return ["train.py", *self.overrides, f"seed={seed}", *COMMON, f"run_dir={self.run_dir(out, seed)}"]

    @property
    def total_steps(self) -> int | None:
        """The run's total_steps where its overrides set it (else the preset's)."""
        steps = [int(o.split("=", 1)[1]) for o in self.overrides if o.startswith("total_steps=")]
        return steps[-1] if steps else None


def _level(n: int) -> list[str]:
    return [] if n == 1 else list(LEVEL4) if n == 4 else [f"experiment=level{n}"]


PIXEL_STEPS = {"level1": 50_000, "level2": None, "level3": None, "level4": None,
               "level5": None, "arena2x": None}  # None: the preset's own total_steps
ROWS = ["level1", "level2", "level3", "level4", "level5", "arena2x"]


def jobs() -> list[Job]:
    out = []
    for row in ROWS:
        base = ARENA2X if row == "arena2x" else _level(int(row[-1]))
        steps = PIXEL_STEPS[row]
        budget = [f"total_steps={steps}"] if steps else []
        if row not in ("level2", "level3", "level4"):  # their pixel rows: the 84x84 presets' runs, below
            # level 1's row: the main job's 100k, below; the arena's: its preset's run at frame skip 2, below
            group = {"level1": "pix50k", "arena2x": "pix64"}.get(row, "pixels")
            out.append(Job(f"pix_{row}", group, row, (*base, *budget), seeds=(0, 1, 2)))
        out.append(Job(f"state_{row}", "state", row, (*base, *STATE, *EPS_BEFORE, "reward=potential", "total_steps=20000",
                                                      "agent.learning_starts=1000", "eval.every_steps=10000"),
                       seeds=(0, 1, 2)))
    # level 4's 64x64 preset until it took level 3's recipe (its pixel row until then)
    out.append(Job("pix_level4", "pix64", "level4", LEVEL4, note="pixels 64x64, the preset before 84x84"))
    out.append(Job("pix_level4_nocue", "cue", "level4",
                   (*LEVEL4, "total_steps=80000", "env.kwargs.level.show_goal_cue=false"),
                   note="trained without the cue band"))
    for name, change, note in (("sparse", "reward=sparse", "no shaping (reward)"),
                               ("explore", "agent.exploration_fraction=0.5", "epsilon over 50% (exploration)"),
                               ("one_orb", "env.kwargs.level.max_orbs=1", "one orb at a time (the task)")):
        out.append(Job(f"abl_level2_{name}", "ablation", "level2",
                       ("experiment=level2", *LEVEL2_64, "reward=potential", "total_steps=40000", change),
                       note=note))
    for row, steps, rewards in (("level2", 150_000, ("potential", "sparse", "potential_reachable")),
                                ("level4", 60_000, ("potential", "sparse"))):
        for reward in rewards:
            out.append(Job(f"rew_state_{row}_{reward}", "reward", row,
                           (*_level(int(row[-1])), *STATE, *EPS_BEFORE, f"total_steps={steps}", "agent.learning_starts=1000",
                            "eval.every_steps=10000", f"reward={reward}"), note=f"state vector, {reward}"))
    state4 = (*LEVEL4, *STATE, "total_steps=60000", "agent.learning_starts=1000",
              "eval.every_steps=10000", "reward=sparse")
    out.append(Job("cuestate_level4_shown", "cuestate", "level4", state4, seeds=(0, 1, 2),
                   note="state vector with the goal entries"))
    out.append(Job("cuestate_level4_hidden", "cuestate", "level4", (*state4, "env.kwargs.level.show_goal_cue=false"),
                   seeds=(0, 1, 2), note="state vector without them (index 2 = 0, flags = colours)"))
    out.append(Job("rew_pix_level2_potential", "reward", "level2",  # the level-2 preset until reward=sparse
                   ("experiment=level2", *LEVEL2_64, "reward=potential", "total_steps=80000"), note="pixels, potential, 80k"))
    # why pixels lag the state vector on level 2: one change each against the 64x64 preset run's
    # first 100k steps (exploration_fraction=0.4: epsilon falls over the same 40k steps).  The
    # 64x64 preset as it was: 400k steps, epsilon over the first 10% (its pixel row until 84x84)
    pix64 = ("experiment=level2", *BEFORE_DRQ, "preprocess=gray64_stack4", "agent.exploration_fraction=0.1", "total_steps=400000")
    out.append(Job("pix_level2", "pix64", "level2", pix64, note="pixels 64x64, the preset before 84x84 (400k steps)"))
    pix2 = ("experiment=level2", *BEFORE_DRQ, "total_steps=100000", "agent.exploration_fraction=0.4")
    gray64 = ("preprocess=gray64_stack4",)
    for name, change, note in (("nature", "model=nature_cnn", "Nature CNN (3 conv + 512), capacity"),
                               ("shift", "agent.augment=random_shift", "random-shift augmentation (DrQ)"),
                               ("res84", "preprocess=gray84_stack4", "84x84 frames, resolution"),
                               ("replay2", "agent.train_freq=2", "2 updates per 4 steps (replay ratio)")):
        # 84x84, the one change outside the noise, run with 3 seeds, became the preset (until DrQ's pairing)
        res84 = name == "res84"
        out.append(Job(f"pixabl_level2_{name}", "pixabl", "level2",
                       (*pix2, change) if res84 else (*pix2, *gray64, change), seeds=(0, 1, 2) if res84 else (0,),
                       note=note))
    # seeds 1 and 2 of the 64x64 settings at 100k (seed 0's is the 400k run's first 100k)
    out.append(Job("pixabl_level2_base", "pixabl", "level2", (*pix2, *gray64), seeds=(1, 2),
                   note="the 64x64 settings (`small_cnn`, 64x64, train_freq 4)"))
    # level 3 with level 2's 84x84 recipe (sparse reward, epsilon over 40k of 100k steps) against
    # its 64x64 preset (pix_level3: reward=potential, epsilon over 8k of 80k)
    # (3 seeds, all above the 64x64 run: the level-3 preset until DrQ's pairing, whose settings
    # BEFORE_DRQ pins), and the 64x64 preset as it was, with explicit overrides
    out.append(Job("pix84_level3", "pix84", "level3",
                   ("experiment=level3", *BEFORE_DRQ, "preprocess=gray84_stack4", "reward=sparse", "total_steps=100000",
                    "agent.exploration_fraction=0.4"), seeds=(0, 1, 2),
                   note="level 3 at 84x84 with the level-2 preset's settings"))
    out.append(Job("pix_level3", "pix64", "level3",
                   ("experiment=level3", *BEFORE_DRQ, "preprocess=gray64_stack4", "reward=potential", "total_steps=80000",
                    "agent.exploration_fraction=0.1"), note="pixels 64x64, the preset before 84x84"))
    # is the budget the fix at 84x84?  The level-2 preset, 2.5x longer (its 3 seeds were still rising at 100k)
    # (epsilon over the same first 40k steps: exploration_fraction is a share of total_steps)
    out.append(Job("pix84_level2_long", "long", "level2",
                   ("experiment=level2", *BEFORE_DRQ, "total_steps=250000", "agent.exploration_fraction=0.16"),
                   note="the level-2 preset for 250k steps"))
    # what speeds the multi-orb levels up: one agent change each on level 2 from the state vector
    # (minutes per run, 2 seeds), the candidates for a pixel run
    diag = ("experiment=level2", *STATE, "total_steps=60000", "agent.learning_starts=1000",
            "eval.every_steps=10000", "reward=sparse")
    for name, change, note in (("base", (), "the preset's agent"),
                               ("nstep10", ("agent.n_step=10",), "10-step returns"),
                               ("freq1", ("agent.train_freq=1",), "an update every step (replay ratio 4x)"),
                               ("freq2", ("agent.train_freq=2",), "an update every 2 steps (replay ratio 2x)"),
                               ("dueling", ("model=dueling_mlp",), "dueling heads"),
                               ("sync250", ("agent.target_update_interval=250",), "target sync every 250"),
                               ("lr1e3", ("agent.lr=1e-3",), "step size 1e-3"),
                               ("gamma97", ("agent.gamma=0.97",), "discount 0.97"),
                               ("batch128", ("agent.batch_size=128",), "batch 128")):
        seeds = (0, 1, 2) if name == "freq2" else (0, 1)  # freq2 is also state2's level-2 row: 3 seeds
        out.append(Job(f"diag_state_level2_{name}", "statediag", "level2", (*diag, *change), seeds=seeds, note=note,
                       extra={"change": " ".join(change)}))
    # level 4 with the same recipe (epsilon over the first 40k of 150k steps), for the pixel cue test
    out.append(Job("pix84_level4", "pix84", "level4",
                   (*LEVEL4, "preprocess=gray84_stack4", "reward=sparse", "total_steps=150000",
                    "agent.exploration_fraction=0.27"), seeds=(0, 1, 2),
                   note="level 4 at 84x84 with the level-2 preset's settings"))
    # the replay ratio from pixels: an update every env step (4x the preset's), the state vector's big change
    out.append(Job("pix84_level2_freq1", "pix84", "level2", ("experiment=level2", *BEFORE_DRQ, "agent.train_freq=1"),
                   seeds=(0, 1, 2), note="the level-2 preset with an update every step"))
    out.append(Job("pix84_level2_batch128", "pix84", "level2", ("experiment=level2", *BEFORE_DRQ, "agent.batch_size=128"),
                   seeds=(0, 1, 2), note="the level-2 preset with batches of 128"))
    # DrQ's answer to more replay from pixels (Kostrikov et al. 2021): random shifts of the sampled
    # frames.  3 seeds ahead of the 84x84 preset's 3, it became the preset: level 2's pixel row
    out.append(Job("pix84_level2_b128shift", "drq", "level2",
                   ("experiment=level2", "agent.batch_size=128", "agent.augment=random_shift"), seeds=(0, 1, 2),
                   note="batches of 128 with random-shift augmentation"))
    # 3 seeds ahead of pix84_level3's 3: the level-3 preset since, level 3's pixel row
    # level 2's DrQ seeds were still rising at 100k: twice the budget, epsilon over the same first 40k
    # steps, so its first 100k steps are the 100k run's (the same seed)
    out.append(Job("pix84_level2_b128shift_long", "long", "level2",
                   ("experiment=level2", "total_steps=200000", "agent.exploration_fraction=0.2"), seeds=(0, 1, 2),
                   note="the level-2 preset (DrQ's pairing) to 200k steps"))
    # the state vector learns level 2 where pixels do not: the preset with an auxiliary head that
    # predicts the state vector from the torso's features (orbcatch/dqn/aux_state.py), lambda = 1.
    # 3 seeds ahead of pix84_level2_b128shift's 3: the level-2 preset until frame skip 2 (below; its
    # baseline row stays level 2's at frame skip 4, the frame-skip-2 run's is its own)
    out.append(Job("pix84_level2_aux1", "pixels", "level2", ("experiment=level2", "agent.aux_state_weight=1.0"),
                   seeds=(0, 1, 2), note="the level-2 preset with the auxiliary state loss at frame skip 4"))
    # the aux preset's seeds were still rising at 100k, as DrQ's were: twice the budget, epsilon over
    # the same first 40k steps (its first 100k steps are the 100k run's); the replay memory is saved
    # so that a run can be extended exactly (resume=<run> total_steps=...)
    out.append(Job("pix84_level2_aux1_long", "long", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "total_steps=200000",
                    "agent.exploration_fraction=0.2", "checkpoint.save_replay=true"), seeds=(0, 1, 2),
                   note="the level-2 preset (the aux loss) to 200k steps"))
    out.append(Job("pix84_level3_aux1", "aux", "level3", ("experiment=level3", "agent.aux_state_weight=1.0"),
                   seeds=(0, 1, 2), note="the level-3 preset with the auxiliary state loss, lambda 1"))
    # the aux loss's weight (level 2: lambda 3 against the preset's 1), and the aux loss on level 4,
    # whose state vector holds the goal (the head must read the band to predict it)
    out.append(Job("pix84_level2_aux3", "aux", "level2", ("experiment=level2", "agent.aux_state_weight=3.0"),
                   seeds=(0, 1, 2), note="the level-2 preset with the auxiliary state loss, lambda 3"))
    # level 4's: 3 seeds above DrQ's 3 on the paired cue episodes, the level-4 preset from 2026-12-24 to
    # 2026-12-25 (frame skip 4, 100k steps), its pixel row until frame skip 2
    out.append(Job("pix84_level4_aux1", "pixels", "level4", ("experiment=level4", *RECIPE3, "agent.aux_state_weight=1.0"),
                   seeds=(0, 1, 2), note="the level-4 preset: DrQ's pairing and the auxiliary state loss"))
    # its twin trained without the band: does the aux run's score come from reading the band?
    out.append(Job("pix84_level4_aux1_nocue", "cue", "level4",
                   ("experiment=level4", *RECIPE3, "agent.aux_state_weight=1.0", "env.kwargs.level.show_goal_cue=false"),
                   seeds=(0, 1, 2), note="level 4 with the aux loss, trained without the cue band"))
    # behaviour cloning says the network is a bound: cloned from 600 expert episodes the Nature CNN
    # plays level 2 at 10.7 where small_cnn plays 6.8 (30 evaluation episodes; docs/ladder.md,
    # "Behaviour cloning"): the aux preset with the Nature CNN (3 conv + 512)
    out.append(Job("pix84_level2_aux1_nature", "aux", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "model=nature_cnn"), seeds=(0, 1, 2),
                   note="the level-2 preset (the aux loss) with the Nature CNN"))
    # the state vector's biggest lever was the replay ratio (an update every 2 env steps: 0.81 of the
    # expert on level 2), which from pixels without DrQ's shifts did not help; DrQ's claim is that
    # the shifts let more updates per frame pay: the aux preset with an update every 2 steps
    out.append(Job("pix84_level2_aux1_freq2", "aux", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "agent.train_freq=2"), seeds=(0, 1, 2),
                   note="the level-2 preset (the aux loss) with an update every 2 env steps"))
    # epsilon falls over the first 40% of the preset's steps, 40k of 100k: over 20k instead, so that
    # more of the replay comes from the greedy policy being learned
    out.append(Job("pix84_level2_aux1_eps20k", "aux", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "agent.exploration_fraction=0.2"),
                   seeds=(0, 1, 2), note="the level-2 preset (the aux loss) with epsilon over the first 20k steps"))
    # does the earlier start hold to twice the budget? epsilon over the same first 20k steps (a share
    # of 0.1 of 200k), against pix84_level2_aux1_long (epsilon over the first 40k)
    out.append(Job("pix84_level2_aux1_eps20k_long", "long", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "total_steps=200000",
                    "agent.exploration_fraction=0.1"), seeds=(0, 1, 2),
                   note="the level-2 preset (the aux loss) to 200k steps, epsilon over the first 20k"))
    # cloning gains from frame skip 2 (6.8 to 8.6; docs/ladder.md, "Behaviour cloning"): the aux preset
    # with a decision every 2 frames, for the same game time (200k agent steps = the preset's 100k at
    # frame skip 4) and epsilon over the same game time (0.4 of 200k = 80k agent steps); gamma, the
    # replay memory, the target interval and train_freq stay in agent steps
    out.append(Job("pix84_level2_aux1_fs2", "pixels", "level2",
                   ("experiment=level2", "agent.aux_state_weight=1.0", "preprocess.frame_skip=2",
                    "total_steps=200000"), seeds=(0, 1, 2),
                   note="the level-2 preset (the aux loss) at frame skip 2, the same game time"))
    # frame skip 2 on level 3: the level-3 preset with a decision every 2 frames, 100k agent steps (half
    # the preset's game time, about its wall-clock) and epsilon over 80k agent steps, the schedule of
    # the level-2 run above (the same game time as the presets' 40k steps)
    out.append(Job("pix84_level3_fs2", "long", "level3",
                   ("experiment=level3", "preprocess.frame_skip=2", "agent.exploration_fraction=0.8"), seeds=(0, 1, 2),
                   note="the level-3 preset at frame skip 2, 100k agent steps"))
    # the same for the preset's full game time: 200k agent steps, epsilon over the same 80k (0.4 of
    # 200k), so that its first 100k steps are the run above step for step
    out.append(Job("pix84_level3_fs2_long", "pixels", "level3",
                   ("experiment=level3", "preprocess.frame_skip=2", "total_steps=200000"), seeds=(0, 1, 2),
                   note="the level-3 preset: frame skip 2, the same game time"))
    # frame skip 2 on level 4's preset (DrQ's pairing and the aux loss), 100k agent steps (half its game
    # time) with epsilon over 80k, as level 3's first frame-skip-2 job; the cue test reads it too
    out.append(Job("pix84_level4_fs2", "long", "level4",
                   ("experiment=level4", "agent.aux_state_weight=1.0", "preprocess.frame_skip=2",
                    "agent.exploration_fraction=0.8"), seeds=(0, 1, 2),
                   note="the level-4 preset at frame skip 2, 100k agent steps"))
    # the same for the preset's full game time: 200k agent steps, epsilon over the same 80k (0.4 of
    # 200k), so that its first 100k steps are the run above step for step (level 3's second job);
    # the level-4 preset from 2026-12-25 until it took the kept band (below), its pixel row until then
    out.append(Job("pix84_level4_fs2_long", "pixels", "level4",
                   ("experiment=level4", "agent.aux_state_weight=1.0", "preprocess.frame_skip=2",
                    "total_steps=200000"), seeds=(0, 1, 2),
                   note="the level-4 preset at frame skip 2 before the kept band"))
    # is the pixel gap on level 4 binding the band's colour to the orbs'? ("Binding the band to the
    # orbs"): the 100k-step run above (the preset's first 100k steps) with the orbs drawn by goodness
    # (a diagnostic, not the game), and with a squeeze-and-excitation gate in the torso (the game)
    fs2_100k = next(j for j in out if j.name == "pix84_level4_fs2").overrides
    for name, change, note in (("orbs", "env.kwargs.level.show_goal_cue=orbs", "the orbs drawn by goodness"),
                               ("se", "model=se_small_cnn", "a squeeze-and-excitation torso")):
        out.append(Job(f"pix84_level4_fs2_{name}", "binding", "level4", (*fs2_100k, change), seeds=(0, 1, 2),
                       note=f"the level-4 preset at frame skip 2, 100k agent steps, {note}", extra={"change": change}))
    # DrQ's shift crops the 2-row cue band off a third of the sampled frames (dqn/augment.py): the
    # preset (200k agent steps) with the band's rows left in place.  3 seeds ahead of
    # pix84_level4_fs2_long's 3 (the mean from 160k on, the paired cue episodes): the level-4 preset
    # since 2026-12-25, its pixel row
    out.append(Job("pix84_level4_fs2_keepband", "pixels", "level4",
                   (*next(j for j in out if j.name == "pix84_level4_fs2_long").overrides, "agent.augment_keep_rows=2"),
                   seeds=(0, 1, 2), note="the level-4 preset, the cue band kept out of the shift",
                   extra={"change": "agent.augment_keep_rows=2"}))
    # the binding left past the kept band: a relational torso (small_cnn + one attention step over the
    # conv map's positions, Zambaldi et al. 2019; it closed the binding in one cloning seed of three),
    # for the preset's first 100k steps (as the orbs run) with the band kept out of the shift
    out.append(Job("pix84_level4_fs2_keepband_rel", "binding", "level4",
                   (*fs2_100k, "agent.augment_keep_rows=2", "model=relational_small_cnn"), seeds=(0, 1, 2),
                   note="the level-4 preset at frame skip 2, 100k agent steps, the band kept out of the shift, "
                        "a relational torso", extra={"change": "agent.augment_keep_rows=2 model=relational_small_cnn"}))
    # which part of frame skip 2 lifts level 3: its 100k run (pix84_level3_fs2) with one thing put back
    # as frame skip 4 has it: epsilon over 40k agent steps (frame skip 4's schedule in agent steps, not
    # in frames), gamma 0.995 (0.99 per 4 frames: frame skip 4's horizon in frames), and in frames the
    # stack's span (8 frames of 2 = 16 frames), the n-step return's (6 steps of 2 = 12 frames) and the
    # target network's interval (2000 agent steps = 4000 frames)
    eps80k = "agent.exploration_fraction=0.8"
    for name, change, note in (("eps40k", ("agent.exploration_fraction=0.4",), "epsilon over 40k agent steps"),
                               ("g0995", (eps80k, "agent.gamma=0.995"), "gamma 0.995 (frame skip 4's horizon in frames)"),
                               ("stack8", (eps80k, "preprocess.frame_stack=8"),
                                "8 stacked frames (frame skip 4's 16 frames of history)"),
                               ("nstep6", (eps80k, "agent.n_step=6"), "6-step returns (frame skip 4's 12 frames)"),
                               ("target2k", (eps80k, "agent.target_update_interval=2000"),
                                "the target synced every 2000 agent steps (frame skip 4's 4000 frames)")):
        out.append(Job(f"pix84_level3_fs2_{name}", "fs2why", "level3",
                       ("experiment=level3", "preprocess.frame_skip=2", *change),
                       seeds=(0, 1, 2), note=f"the level-3 preset at frame skip 2, 100k agent steps, {note}",
                       extra={"change": change[-1], "what": note}))
    # the other way round: frame skip 4 (the preset before, 100k steps, epsilon over 40k) with the
    # n-step return over fewer frames: 3 steps span 12 frames there, 2 span 8 and 1 spans 4 (frame
    # skip 2's 3 steps: 6). Does a shorter return lift frame skip 4 toward frame skip 2?
    for n in (1, 2):
        out.append(Job(f"pix84_level3_fs4_nstep{n}", "fs4nstep", "level3",
                       ("experiment=level3", "agent.batch_size=128", "agent.augment=random_shift", f"agent.n_step={n}"),
                       seeds=(0, 1, 2), note=f"the level-3 preset at frame skip 4, {n}-step returns ({4 * n} frames)"))
    # level 4's preset run on: 320k agent steps, epsilon over the same 80k (0.25 of 320k), so that its
    # first 200k steps are pix84_level4_fs2_long step for step; its checkpoints keep the replay memory,
    # so that resume=<its run dir> total_steps=<more> goes on as the same run
    out.append(Job("pix84_level4_fs2_320k", "long", "level4",
                   ("experiment=level4", "agent.aux_state_weight=1.0", "preprocess.frame_skip=2",
                    "total_steps=320000", "agent.exploration_fraction=0.25", "checkpoint.save_replay=true"), seeds=(0, 1, 2),
                   note="the level-4 preset at frame skip 2, run on to 320k agent steps"))
    # and on to 480k: its 320k run's directory copied and resumed (resume=, total_steps=480000; epsilon
    # reached its floor at 80k, so the longer schedule changes nothing): the same network, optimizer,
    # replay memory and counters; only the episodes in flight at 320k start anew (the env's state is not saved)
    long4 = next(j for j in out if j.name == "pix84_level4_fs2_320k")
    out.append(Job("pix84_level4_fs2_480k", "long", "level4",
                   (*(o for o in long4.overrides if not o.startswith("total_steps=")), "total_steps=480000"),
                   seeds=(0,), note="the level-4 preset at frame skip 2, its 320k run resumed to 480k agent steps",
                   extra={"resume_from": long4.name}))
    # level 2's earlier start on level 3 (the level-3 preset, epsilon over 20k of its 100k steps)
    out.append(Job("pix84_level3_eps20k", "aux", "level3", ("experiment=level3", "agent.exploration_fraction=0.2"),
                   seeds=(0, 1, 2), note="the level-3 preset with epsilon over the first 20k steps"))
    # level 3's preset at frame skip 4 (2026-12-21 to 2026-12-25), its pixel row until frame skip 2
    out.append(Job("pix84_level3_b128shift", "drq", "level3",
                   ("experiment=level3", "agent.batch_size=128", "agent.augment=random_shift"), seeds=(0, 1, 2),
                   note="level 3 with DrQ's pairing"))
    # level 4 with DrQ's pairing for the pixel cue test (100k steps, epsilon over the first 40k):
    # 3 seeds above the 64x64 preset's run, the level-4 preset until it took the aux loss (2026-12-24)
    out.append(Job("pix84_level4_b128shift", "drq", "level4",
                   ("experiment=level4", *RECIPE3),
                   seeds=(0, 1, 2), note="pixels 84x84, DrQ's pairing"))
    out.append(Job("pix84_level4_b128shift_nocue", "cue", "level4",
                   ("experiment=level4", *RECIPE3, "env.kwargs.level.show_goal_cue=false"),
                   seeds=(0, 1, 2), note="level 4 with DrQ's pairing, trained without the cue band"))
    # level 1 at the main job's own budget (python train.py: 100k steps), its pixel row; pix_level1
    # above is the same recipe stopped at 50k
    out.append(Job("pix_level1_main", "pixels", "level1", (), seeds=(0, 1, 2), note="the main job, 100k steps"))
    # levels 5 and the 2x arena with level 3's recipe (84x84, reward=sparse, 100k steps, epsilon over
    # the first 40k, DrQ's pairing), against their 64x64 presets' runs (pix_level5, pix_arena2x)
    for row, base in (("level5", ["experiment=level5"]), ("arena2x", ARENA2X)):
        out.append(Job(f"pix84_{row}_b128shift", "drq_wide", row, (*base, *RECIPE3), seeds=(0, 1, 2),
                       note="pixels 84x84, DrQ's pairing"))
    # the arena is 800 units wide: in an 84x84 frame an orb (24 units) is 2.5 pixels wide and 5 high;
    # 84x168 frames keep the pixels square, the orbs as wide as on level 2 (the resolution that helped there)
    wide = ("env.kwargs.obs_size=[84,168]", "preprocess.resize=[84,168]")
    out.append(Job("pix84x168_arena2x_b128shift", "drq_wide", "arena2x",
                   (*ARENA2X, *RECIPE3, *wide), seeds=(0, 1, 2),
                   note="pixels 84x168 (square pixels), DrQ's pairing"))
    # level 5 and the arena (level 2's orbs, 2x wide) with the presets of levels 2 and 4: frame skip 2
    # for 200k agent steps (the game time of the runs above), DrQ's pairing and the aux loss; the
    # arena's preset since 2026-12-25 (its pixel row)
    for row, base in (("level5", ["experiment=level5"]), ("arena2x", ARENA2X)):
        out.append(Job(f"pix84_{row}_fs2aux", "pixels" if row == "arena2x" else "drq_wide", row,
                       (*base, *(o for o in RECIPE3 if not o.startswith("total_steps=")), "total_steps=200000",
                        "agent.aux_state_weight=1.0", "preprocess.frame_skip=2"),
                       seeds=(0, 1, 2), note="pixels 84x84, frame skip 2, DrQ's pairing, the aux loss"))
    # level 5 needs more game time than the arena (from the state vector it leaves random only after 150k
    # steps at frame skip 4): the same recipe to 320k agent steps, epsilon over the same first 80k (0.25
    # of 320k), so that its first 200k steps are pix84_level5_fs2aux's; the replay memory saved to go on
    fs2aux5 = next(j for j in out if j.name == "pix84_level5_fs2aux")
    out.append(Job("pix84_level5_fs2aux_320k", "long", "level5",
                   (*(o for o in fs2aux5.overrides if not o.startswith(("total_steps=", "agent.exploration_fraction="))),
                    "total_steps=320000", "agent.exploration_fraction=0.25", "checkpoint.save_replay=true"),
                   seeds=(0, 1, 2), note="level 5, pixels 84x84, frame skip 2, DrQ's pairing, the aux loss, 320k agent steps"))
    # the state vector with what level 2's diagnostics found: twice the replay ratio, the sparse
    # score, 60k steps (level 2's row: the diagnostics' own train_freq=2 runs)
    for row in ("level3", "level4", "level5", "arena2x"):
        base = ARENA2X if row == "arena2x" else _level(int(row[-1]))
        out.append(Job(f"state2_{row}", "state2", row, (*base, *STATE, "total_steps=60000", "agent.learning_starts=1000",
                                                         "eval.every_steps=10000", "reward=sparse", "agent.train_freq=2"),
                       seeds=(0, 1, 2), note="state vector, train_freq 2, sparse, 60k"))
    # is it the budget? state2's levels 4 and 5 run on to 300k steps, epsilon over the same first 6k
    # (0.02 of 300k), so that their first 60k steps are state2's runs step for step
    for row in ("level4", "level5"):
        state2 = next(j for j in out if j.name == f"state2_{row}").overrides
        out.append(Job(f"state2long_{row}", "state2long", row, (*state2, "total_steps=300000", "agent.exploration_fraction=0.02"),
                       seeds=(0, 1, 2), note="state vector, train_freq 2, sparse, 300k"))
    # level 4 from the state vector at frame skip 2 (what lifted levels 2-4 from pixels): 300k agent
    # steps, epsilon over the same frames (12k agent steps)
    long4 = next(j for j in out if j.name == "state2long_level4").overrides
    out.append(Job("state2long_level4_fs2", "state2long", "level4",
                   (*long4, "preprocess.frame_skip=2", "agent.exploration_fraction=0.04"), seeds=(0, 1, 2),
                   note="state vector, train_freq 2, sparse, 300k agent steps at frame skip 2"))
    # why level 5 is not learned even from the state vector: level 5 is level 4 plus pegs, a 1.5x
    # wider arena and 4 orbs every 10 steps; state2's agent with one of the three taken back each
    state5 = next(j for j in out if j.name == "state2_level5").overrides
    for name, change, note in (("nopegs", ("env.kwargs.level.obstacles=[]",), "no pegs"),
                               ("narrow", ("env.kwargs.level.arena_scale=1.0",), "level 4's width (arena 1.0)"),
                               ("orbs3", ("env.kwargs.level.max_orbs=3", "env.kwargs.level.spawn_interval=12"),
                                "level 4's orbs (3, every 12 steps)")):
        out.append(Job(f"diag5_{name}", "level5diag", "level5", (*state5, *change), seeds=(0, 1),
                       note=note, extra={"change": " ".join(change)}))
    out = [_pin_keep_rows(_pin_arena(_pin_fs4(_pin_aux(j)))) for j in out]
    cur = ("experiment=curriculum", "total_steps=60000", "curriculum.promote_at=0.6")
    out.append(Job("cur_curriculum", "curriculum", "level5", cur, seeds=(0, 1, 2), note="levels 1 -> 5"))
    out.append(Job("cur_scratch", "curriculum", "level5", (*cur, "curriculum.levels=[5]"), seeds=(0, 1, 2),
                   note="level 5 only"))
    return out


def _pin_aux(job: Job) -> Job:
    """A level-2 or level-4 job that does not set the auxiliary state loss runs without it (NO_AUX)."""
    if not {"experiment=level2", "experiment=level4"} & set(job.overrides) or any(o.startswith("agent.aux_state_weight=") for o in job.overrides):
        return job
    return replace(job, overrides=(*job.overrides, NO_AUX))


def _pin_keep_rows(job: Job) -> Job:
    """A level-4 job that does not set ``agent.augment_keep_rows`` runs with the shift cropping the cue
    band, as the preset did before it took the kept band (2026-12-25)."""
    if "experiment=level4" not in job.overrides or any(o.startswith("agent.augment_keep_rows=") for o in job.overrides):
        return job
    return replace(job, overrides=(*job.overrides, "agent.augment_keep_rows=0"))


def _pin_arena(job: Job) -> Job:
    """An arena job runs with the arena's preset before 2026-12-25 (ARENA2X_BEFORE) in each setting it
    does not set itself (the preset's own run, pix84_arena2x_fs2aux, sets them all)."""
    if "experiment=arena2x" not in job.overrides:
        return job
    pins = [pin for key, pin in ARENA2X_BEFORE if not any(o.startswith(key) for o in job.overrides)]
    return replace(job, overrides=(*job.overrides, *pins))


def _pin_fs4(job: Job) -> Job:
    """A level-2, -3 or -4 job that does not set the frame skip or the budget runs at its preset's
    before the preset took frame skip 2 (level 2 on 2026-12-24, levels 3 and 4 on 2026-12-25): a
    decision every 4 frames, 100k steps."""
    if not {"experiment=level2", "experiment=level3", "experiment=level4"} & set(job.overrides):
        return job
    pins = [pin for key, pin in (("preprocess.frame_skip=", "preprocess.frame_skip=4"), ("total_steps=", "total_steps=100000"))
            if not any(o.startswith(key) for o in job.overrides)]
    return replace(job, overrides=(*job.overrides, *pins))
