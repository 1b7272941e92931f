# @package _global_
# Level 3 from pixels: good (yellow) and bad (purple) orbs.
# Measured (seeds 0, 1, 2, torch_threads=1, one core each of this 2-core CPU machine; docs/ladder.md):
# 100,000 steps in 37-58 min -> game score 6.0 [4.5, 8.7] (median [min, max]), 70% [69%, 75%]
# of the good orbs caught; random -4.9, scripted expert 24.0: 0.25 of the expert's score, NOT learned
# to the expert's level.  Level 2's recipe (84x84 frames, reward=sparse, epsilon over the first 40k
# steps, DrQ's pairing: random shifts with batches of 128).  Without the shifts, batches of 32 (the
# preset before, 22-26 min): -2.5 [-2.7, 0.7], 43% caught; every DrQ seed ended above every one of its seeds.
# agent.exploration_fraction=0.2 (epsilon over 20k steps, level 2's earlier start; seeds 0, 1, 2): 5.0 [5.0, 6.4],
# level with epsilon over 40k (means at 60k/80k/100k 7.4 / 4.7 / 2.7 against 4.3 / 4.1 / 2.7), not earlier.
# preprocess.frame_skip=2 agent.exploration_fraction=0.8 (a decision every 2 frames, 100k agent steps: half the
# game time; seeds 0 and 1, 28-31 min): 15.6 and 13.9 (82% / 81% caught; expert 22.2 at that rate: 0.63-0.70),
# above the preset from 40k steps on; not yet 3 seeds, so the preset keeps frame skip 4 (docs/ladder.md).
# From the state vector: 13.9 / 80% in 60k steps with agent.train_freq=2 (agent.augment=null: no frames to shift).
# Reproduce: python train.py experiment=level3 (add torch_threads=1 agent.actor_learner=false to match).
defaults:
  - override /env: level3
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level3, env: level3}  # what the preset is for: env=<other> contradicts it
total_steps: 100000
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 40k steps, as the runs above
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
