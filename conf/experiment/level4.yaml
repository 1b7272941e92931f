# @package _global_
# Level 4 from pixels: the good colour flips every 150 steps; the band at the top shows it.
# Measured (seed 0, torch_threads=1 on this shared 2-core CPU machine; docs/ladder.md):
# 150,000 steps in 24.3 min -> game score -4.3, 29% of the good orbs caught (best evaluation
# -2.6 / 38% at 60k); random -5.4, scripted expert 23.6.  NOT learned within this budget, and
# the agent ignores the band (wrong band at evaluation: -4.2).  Level 3's recipe (84x84, sparse,
# DrQ's pairing: preprocess=gray84_stack4 reward=sparse total_steps=100000 agent.exploration_fraction=0.4
# agent.batch_size=128 agent.augment=random_shift), seeds 0 and 1, 34-45 min: -2.8 and -3.5; seed 0 reads
# the band (always wrong: 1.6 points lower on 50 paired seeds), seed 1 barely (0.5).  From the state vector (seed 0): -0.4 /
# 50% in 20k steps, and a wrong goal entry drops it to -6.5.
# Reproduce: python train.py experiment=level4 (add torch_threads=1 to match).
defaults:
  - override /env: level4

preset: {name: level4, env: level4}  # what the preset is for: env=<other> contradicts it
total_steps: 150000
