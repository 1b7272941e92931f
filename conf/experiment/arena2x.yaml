# @package _global_
# A 2x arena from pixels: level 2's orbs, up to 5 at once (max_orbs), in an 800-wide arena.
# Measured (seed 0, torch_threads=1 on this shared 2-core CPU machine; docs/ladder.md):
# 40,000 steps in 12.0 min -> game score -3.9, 18% of the good orbs caught (best
# evaluation -3.8 at 10k); random -4.0, scripted expert 3.2.  NOT learned
# (the budget is what this machine had left, not a recommendation).
# Level 3's recipe instead (preprocess=gray84_stack4 reward=sparse total_steps=100000
# agent.exploration_fraction=0.4 agent.batch_size=128 agent.augment=random_shift; seed 0, 39 min of a
# core): -3.0 / 29% caught, just above random; the same in 84x168 frames (square pixels): -4.1, at 1.7x the time.
# Reproduce: python train.py experiment=arena2x (add torch_threads=1 to match).
defaults:
  - override /env: level2

env:
  kwargs:
    level:
      name: arena2x
      arena_scale: 2.0
      max_orbs: 5
preset: {name: arena2x, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 40000
