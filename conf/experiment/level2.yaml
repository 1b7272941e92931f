# @package _global_
# Level 2 from pixels: 3 orbs at once, faster, wall bounces.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, on a 2-core CPU machine, one
# core each with a training run on the other; docs/ladder.md, "Frame skip 2: level 2's preset now"):
# 200,000 agent steps at frame skip 2 (400k frames of game time) in 67-69 min -> game score
# 14.4 [13.9, 17.5] (median [min, max]), 80% [79%, 82%] of the good orbs caught (means of the last
# five evaluations 15.5 / 14.0 / 13.9);
# random -3.9, scripted expert 16.2 at this control rate (15.5 at frame skip 4): LEARNED to the
# goal of 80% of the expert: 0.89 [0.86, 1.08] of 16.2.  At 100k agent steps (33-35 min; total_steps=100000
# agent.exploration_fraction=0.8 is the same run to there) 12.6 / 13.5 / 9.6.
# Frame skip 2: a decision every 2 frames, so the 4 stacked frames span 8 frames, not 16.  The preset
# before, at frame skip 4 for the same game time (preprocess.frame_skip=4 total_steps=100000, epsilon
# over the same 160k frames), scored 8.0 [5.7, 8.6] (72% caught) in 45-50 min, and to 200k steps
# (82 min) 9.7 and 8.9.  Not the updates: agent.train_freq=2 at frame skip 4 (the same updates per
# frame, 2 seeds, 90 min) ended level with that preset.  Cloning the expert gains from it too (6.8 to 8.6).
# At frame skip 4 (the preset before; docs/ladder.md has these runs):
# The auxiliary state loss (agent.aux_state_weight=1.0, orbcatch/dqn/aux_state.py): a second,
# linear head predicts the state vector (what obs_type=state observes) from the conv features,
# trained with the TD loss; the agent still acts from pixels alone.  Without it (the preset
# before) the same seeds scored 5.7 [1.8, 6.1] at 100k and 8.7 [6.1, 9.0] at 200k steps
# (total_steps=200000 agent.exploration_fraction=0.2 agent.aux_state_weight=0); with it each seed's
# mean over its evaluations from 60k to 100k steps is above its own seed's without it (6.6 / 4.5 /
# 5.0 against 3.0 / 3.3 / 3.5).  To 200k steps (total_steps=200000 agent.exploration_fraction=0.2,
# seeds 0 and 1, 82 min each): 9.7 and 8.9 (0.57-0.63 of the expert); the means of the last five
# evaluations 9.4 / 9.7 against 6.9 / 7.4 without the aux loss, flat from 160k on.
# agent.aux_state_weight=3.0 (seeds 0, 1) is level with 1.0 at 100k (means at 60k-100k 6.8 / 4.4).
# model=nature_cnn (seeds 0, 1, 94-99 min each): 8.3 / 9.5 at 100k (means at 60k-100k 6.4 / 8.7),
# what small_cnn reaches in 200k steps, in about the same time of a core; the preset keeps small_cnn.
# agent.train_freq=2 (seeds 0, 1, 90 min each): level with train_freq 4 (means at 60k-100k 6.0 / 6.0).
# agent.exploration_fraction=0.2 (epsilon over 20k steps; seeds 0, 1, 2): means at 30k-60k 3.7-4.3
# (the preset: 1.2-1.9), then flat; level at 100k (means at 60k-100k 6.3 / 6.8 / 6.4, finals
# 6.6 [5.6, 8.4]) and, to 200k with epsilon over the same 20k (seed 0), at 200k (mean at 160k-200k 9.4).
# DrQ's pairing (Kostrikov et al. 2021): each sampled frame shifted by up to 4 pixels
# (agent.augment=random_shift) and batches of 128.  The preset with batches of 32 and no shifts
# (and no aux loss) scored 0.7 [-1.3, 0.8] (53% caught) at 100k in 25-31 min; every DrQ seed ended
# above every one of those.  Without the shifts, more replay (batches of 128, or an update every
# step) fell behind it.
# 84x84 frames: the one change of the 64x64 ablation outside the noise (64x64 scored -2.0 [-2.4, -1.5]).
# reward=sparse: shaping toward the lowest orb (reward=potential) slows the state-vector agent
# on this level (1.8 vs 8.5 at 40k).
# From the state vector, add agent.aux_state_weight=0 agent.augment=null (the aux loss and the
# shifts need frames) and agent.batch_size=32 to match docs/ladder.md's state-vector runs:
# env.kwargs.obs_type=state model=mlp preprocess=none preprocess.frame_skip=4 ...
# Reproduce: python train.py experiment=level2 (add torch_threads=1 agent.actor_learner=false to match;
# preprocess.frame_skip=4 total_steps=100000 for the preset before).
defaults:
  - override /env: level2
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level2, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 200000          # agent steps at frame skip 2: 400k frames, the game time of 100k steps at frame skip 4
preprocess:
  frame_skip: 2               # a decision every 2 frames (the preset before: 4)
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 80k steps (160k frames, as before)
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
  aux_state_weight: 1.0       # the auxiliary state loss, lambda = 1 (dqn/aux_state.py)
