# @package _global_
# Level 5 from pixels: pegs, 4 orbs, a 1.5x wider arena.
# Measured (seed 0, torch_threads=1, one core of a 2-core CPU machine; docs/ladder.md): 50,000 steps
# in 3.8 min (AMD EPYC, the other core running set-up; 12.3 min on the first machine, shared) ->
# game score -3.7, 23% of the good orbs caught (the first run: -5.1 / 17%); random -4.7, scripted
# expert 5.8.  NOT learned: at the random agent's level (the budget is what this machine had
# left, not a recommendation).
# Why (docs/ladder.md, "Why level 5 is not learned"): even from the state vector it stays near
# random; taking back one of pegs / width / orbs lifts it from 0.08 to 0.11-0.22 of the way to the
# expert, level 4 (all three back) reaches 0.38: the difficulties add up, none blocks alone.
# Run on to 300k steps the state vector leaves random after 150k (0.48 of the way to the expert at
# 300k, one seed; docs/ladder.md, "Level 4's ceiling"): a pixel run needs far more than this budget.
# The arena's preset on this level for 320k agent steps (preprocess=gray84_stack4 reward=sparse
# agent.batch_size=128 agent.augment=random_shift agent.aux_state_weight=1.0 preprocess.frame_skip=2
# total_steps=320000 agent.exploration_fraction=0.25; seed 0, 107 min): -4.2, 25% caught, where
# random scores -4.2 at that rate: not learned either (docs/ladder.md, "Level 5 with the arena's preset").
# Reproduce: python train.py experiment=level5 (add torch_threads=1 to match).
defaults:
  - override /env: level5

preset: {name: level5, env: level5}  # what the preset is for: env=<other> contradicts it
total_steps: 50000
