# @package _global_
# Level 3 from pixels: good (yellow) and bad (purple) orbs.
# Measured (seed 0, torch_threads=1 on this shared 2-core CPU machine; docs/ladder.md):
# 80,000 steps in 16.5 min -> game score -3.5, 30% of the good orbs caught (best evaluation
# -2.3 / 41% at 30k); random -4.9, scripted expert 24.0.  NOT learned within this budget
# (from the state vector: 1.2 / 57% in 20k steps).
# Reproduce: python train.py experiment=level3 (add torch_threads=1 to match).
defaults:
  - override /env: level3

preset: {name: level3, env: level3}  # what the preset is for: env=<other> contradicts it
total_steps: 80000
