# @package _global_
# Level 4 from pixels: the good colour flips every 150 steps; the band at the top shows it.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, this 2-core CPU machine, two or
# three runs sharing its two cores; docs/ladder.md, "Level 4's pixel gap"): 200,000 agent steps at
# frame skip 2 in 87-94 min -> game score 2.0 [0.7, 4.4], 62% [58%, 70%] of the good orbs caught;
# the mean of the evaluations from 160k on 2.0 [1.5, 3.9]; random -5.4, scripted expert 23.9.  The
# expert also reads the goal clock, which no frame shows; against the expert that follows the band
# only (14.4) it is 0.37 [0.31, 0.49] of the way from random in the final evaluation.  On the cue
# test's 50 paired episodes (benchmarks/ladder_cue.py) 5.28 / 3.84 / 2.94 with the band, and a band
# that always shows the wrong colour costs it 10.8-13.6 points an episode (p < 1e-9).
# agent.augment_keep_rows=2: DrQ's shift crops the 2-row band off a third of the sampled frames; the
# preset puts those rows back.  Without it (the preset before, 85-104 min): 0.6 [-1.3, 5.2], mean from
# 160k 0.5 / -1.1 / -1.2, paired 1.94 / 0.12 / -0.24: every kept-band seed above every one of those
# in the mean from 160k and on the paired episodes.
#
# The preset before (agent.augment_keep_rows=0), as measured:
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, this 2-core CPU machine, three
# runs sharing its two cores; docs/ladder.md, "Frame skip 2: level 4's preset now"): 200,000 agent
# steps at frame skip 2 (400k frames of game time) in 85-104 min -> game score 0.6 [-1.3, 5.2]
# (median [min, max]), 57% [53%, 70%] of the good orbs caught; random -5.4, scripted expert 23.9 at
# this control rate (23.6 at frame skip 4).  NOT learned: 0.20 [0.14, 0.36] of the way from random
# to the expert.  But it reads the goal from the pixels: on 50 paired episodes
# (benchmarks/ladder_cue.py) it scores 1.94 / 0.12 / -0.24 with the band, and a band that always
# shows the wrong colour costs it 6.2-9.4 points an episode (Wilcoxon p < 2e-9), a hidden one 3.4-6.0.
# The expert also reads the goal clock, which no frame shows; the expert that follows the band only
# scores 14.4, and the preset is 0.30 [0.21, 0.54] of the way from random to it.  Longer (seed 0,
# total_steps=320000 agent.exploration_fraction=0.25 checkpoint.save_replay=true, then resumed to
# 480k): 4.42 at 320k and 4.84 at 480k on the paired episodes (1.94 at 200k): level from 320k on,
# 162 min in all ("Level 4's run on to 480k agent steps").
# The preset before, at frame skip 4 for the same game time (preprocess.frame_skip=4
# total_steps=100000, 36-47 min): -2.7 [-3.6, -1.2], and -2.48 / -1.94 / -1.88 on those episodes
# (wrong band: -3.4 to -4.4); every frame-skip-2 seed above every one of those there and in the
# mean of its last five evaluations.  Levels 2's and 3's change (their presets' since 2026-12-24/25).
# The auxiliary state loss (agent.aux_state_weight=1.0, orbcatch/dqn/aux_state.py): a linear head
# predicts the state vector, which on this level holds the goal, from the conv features; the
# agent still acts from pixels alone.  At frame skip 4: DrQ alone (agent.aux_state_weight=0, 34-45
# min) scored -3.5 [-4.2, -2.8], and -3.26 to -3.84 on the paired episodes (every aux seed above
# every one of those); a wrong band cost it 0.5-1.6 points.  Trained without the band
# (env.kwargs.level.show_goal_cue=false, 3 seeds) the aux preset scores -4.50 / -4.34 / -3.96 on
# those episodes, 2.0-2.4 below the same seed seeing the band (DrQ alone's twin: -4.06 to -4.18):
# what the aux loss adds is read from the band.
# Level 3's recipe: 84x84 frames, reward=sparse, DrQ's pairing (random shifts with batches of
# 128).  The preset before it (64x64, reward=potential, 150k steps, batches of 32, seed 0, 24 min):
# -4.3 / 29% caught, and it ignored the band (wrong band: -4.2).  From the state vector (seed 0):
# -0.4 / 50% in 20k steps, and a wrong goal entry drops it to -6.5 (env.kwargs.obs_type=state
# model=mlp preprocess=none preprocess.frame_skip=4 agent.augment=null agent.aux_state_weight=0
# agent.batch_size=32 agent.exploration_fraction=0.1 reward=potential total_steps=20000
# agent.learning_starts=1000; the aux loss and the shifts need frames).
# Reproduce: python train.py experiment=level4 (add torch_threads=1 agent.actor_learner=false to match;
# preprocess.frame_skip=4 total_steps=100000 for the preset before).
defaults:
  - override /env: level4
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level4, env: level4}  # what the preset is for: env=<other> contradicts it
total_steps: 200000          # agent steps at frame skip 2: 400k frames, the game time of 100k steps at frame skip 4
preprocess:
  frame_skip: 2               # a decision every 2 frames (the preset before: 4)
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 80k steps (160k frames, as before)
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
  aux_state_weight: 1.0       # the auxiliary state loss, lambda = 1 (dqn/aux_state.py): the goal is in the state
  augment_keep_rows: 2        # the top 2 rows (the cue band) left out of the shift (dqn/augment.py)
