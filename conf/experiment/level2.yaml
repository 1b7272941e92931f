# @package _global_
# Level 2 from pixels: 3 orbs at once, faster, wall bounces.
# Measured (seed 0, torch_threads=1 on this shared 2-core CPU machine; docs/ladder.md):
# 80,000 steps in 17.1 min -> game score -2.6, 32% of the good orbs caught (best evaluation
# -0.7 / 46% at 60k); random -4.3, scripted expert 15.5.  NOT learned within this budget: the
# same DQN from the state vector reaches 0.5 / 52% in 20k steps, and level 2 with one orb
# (env.kwargs.level.max_orbs=1) reaches 64% in 40k: choosing among several fast orbs from
# 64x64 frames is what the budget does not cover.
# Reproduce: python train.py experiment=level2 (add torch_threads=1 to match).
defaults:
  - override /env: level2

preset: {name: level2, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 80000
