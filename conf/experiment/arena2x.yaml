# @package _global_
# A 2x arena from pixels: level 2's orbs, up to 5 at once (max_orbs), in an 800-wide arena, with level
# 2's preset: 84x84 frames, reward=sparse, DrQ's pairing, the auxiliary state loss, a decision every 2
# frames for 200k agent steps.
# Measured (seeds 0, 1, 2, torch_threads=1 agent.actor_learner=false, this 2-core CPU machine, one
# core per run beside another run or three runs on the two cores; docs/ladder.md, "Levels 5 and the
# 2x arena at frame skip 2"): 200,000 agent steps in 69-87 min -> game score 1.3 [1.2, 2.0], 56%
# [55%, 58%] of the good orbs caught (means of their evaluations from 120k on 0.1, 0.3, 0.8);
# random -4.4, scripted expert 4.1 (64% caught) at this control rate: 0.67 [0.66, 0.75] of the way
# from random to the expert, 0.32 [0.29, 0.49] of its score.  Learned part of the way.
# The preset before (64x64, reward=potential, 40k steps at frame skip 4, batches of 32; seed 0, 12 min):
# -3.9, 18% caught, at the random agent's level (-4.0; expert 3.2).  Level 3's recipe at frame skip 4
# (preprocess=gray84_stack4 reward=sparse total_steps=100000 agent.exploration_fraction=0.4
# agent.batch_size=128 agent.augment=random_shift, 39 min): -3.0 / 29% caught, just above random; the
# same in 84x168 frames (square pixels): -4.1, at 1.7x the time.
# Reproduce: python train.py experiment=arena2x (add torch_threads=1 agent.actor_learner=false to match;
# preprocess=gray64_stack4 reward=potential total_steps=40000 preprocess.frame_skip=4
# agent.exploration_fraction=0.1 agent.batch_size=32 agent.augment=null agent.aux_state_weight=0 for the
# preset before).
defaults:
  - override /env: level2
  - override /reward: sparse
  - override /preprocess: gray84_stack4

env:
  kwargs:
    level:
      name: arena2x
      arena_scale: 2.0
      max_orbs: 5
preset: {name: arena2x, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 200000          # agent steps at frame skip 2: 400k frames, the game time of 100k steps at frame skip 4
preprocess:
  frame_skip: 2               # a decision every 2 frames (the preset before: 4)
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 80k steps
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
  aux_state_weight: 1.0       # the auxiliary state loss, lambda = 1 (dqn/aux_state.py)
