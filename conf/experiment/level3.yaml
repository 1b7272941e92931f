# @package _global_
# Level 3 from pixels: good (yellow) and bad (purple) orbs.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, one core each of this 2-core CPU
# machine beside another training run; docs/ladder.md, "Frame skip 2: level 3's preset now"):
# 200,000 agent steps at frame skip 2 (400k frames of game time) in 60-62 min -> game score
# 20.2 [17.6, 20.8] (median [min, max]), 85% [83%, 85%] of the good orbs caught (means of the last
# five evaluations 19.5 / 18.0 / 19.0); random -4.9, scripted expert 22.2 at this control rate (24.0 at
# frame skip 4): 0.91 [0.79, 0.94] of 22.2.  LEARNED to the goal of 80%: the median is 0.91;
# seed 0's last evaluation (17.6) is 0.79, its mean over 160k-200k 19.5 (0.88).
# At 100k agent steps (28-31 min; total_steps=100000 agent.exploration_fraction=0.8 is the same run
# to there) 15.6 / 13.9 / 17.1.
# The preset before, at frame skip 4 for the same game time (preprocess.frame_skip=4 total_steps=100000,
# epsilon over the same 160k frames), scored 6.0 [4.5, 8.7] (70% caught) in 37-58 min; every
# frame-skip-2 seed ended above every one of those.  Level 2's change (its preset's since 2026-12-24).
# At frame skip 4 (the preset before; docs/ladder.md has these runs): level 2's recipe (84x84
# frames, reward=sparse, epsilon over the first 40k steps, DrQ's pairing: random shifts with batches
# of 128); without the shifts, batches of 32: -2.5 [-2.7, 0.7], 43% caught, every DrQ seed above.
# agent.exploration_fraction=0.2 (epsilon over 20k steps; seeds 0, 1, 2): 5.0 [5.0, 6.4], level with
# epsilon over 40k, not earlier.  agent.aux_state_weight=1.0 (level 2's aux loss): 6.0 [5.3, 8.8],
# not shown to help, so the preset goes without it.
# From the state vector: 13.9 / 80% in 60k steps with agent.train_freq=2 (agent.augment=null: no frames
# to shift; agent.batch_size=32 and preprocess.frame_skip=4 as docs/ladder.md's state-vector runs).
# Reproduce: python train.py experiment=level3 (add torch_threads=1 agent.actor_learner=false to match;
# preprocess.frame_skip=4 total_steps=100000 for the preset before).
defaults:
  - override /env: level3
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level3, env: level3}  # what the preset is for: env=<other> contradicts it
total_steps: 200000          # agent steps at frame skip 2: 400k frames, the game time of 100k steps at frame skip 4
preprocess:
  frame_skip: 2               # a decision every 2 frames (the preset before: 4)
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 80k steps (160k frames, as before)
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
