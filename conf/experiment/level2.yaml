# @package _global_
# Level 2 from pixels: 3 orbs at once, faster, wall bounces.
# Measured (seeds 0, 1, 2, torch_threads=1, one core each of this 2-core CPU machine; docs/ladder.md):
# 100,000 steps in 25-31 min -> game score 0.7 [-1.3, 0.8] (median [min, max]), 53% [43%, 54%]
# of the good orbs caught; random -4.3, scripted expert 15.5.  NOT learned to the expert's level.
# 84x84 frames: the one change of the level-2 pixel ablation outside the noise.  The 64x64 preset
# it replaced scored -2.0 [-2.4, -1.5] (38% [34%, 41%]) at 100k with the same settings, and 0.1 after
# 400,000 steps (106 min, seed 0).  Every 84x84 seed ended above every 64x64 one.
# The same DQN from the state vector reaches 8.4 at 100k and 12.0 at its best (140k).
# reward=sparse: shaping toward the lowest orb (reward=potential) slows the state-vector agent
# on this level (1.8 vs 8.5 at 40k); from pixels it was ahead at 40k-60k and level at 80k
# (-2.6 vs -2.2), one seed each at 64x64, the potential run stopping there.
# Reproduce: python train.py experiment=level2 (add torch_threads=1 agent.actor_learner=false to match).
defaults:
  - override /env: level2
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level2, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 100000
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 40k steps, as the runs above
