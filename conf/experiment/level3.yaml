# @package _global_
# Level 3 from pixels: good (yellow) and bad (purple) orbs.
# Measured (seeds 0, 1, 2, torch_threads=1, one core each of this 2-core CPU machine; docs/ladder.md):
# 100,000 steps in 22-26 min -> game score -2.5 [-2.7, 0.7] (median [min, max]), 43% [38%, 58%]
# of the good orbs caught; random -4.9, scripted expert 24.0.  NOT learned to the expert's level.
# Level 2's recipe (84x84 frames, reward=sparse, epsilon over the first 40k steps).  The 64x64
# preset it replaced (reward=potential, 80k steps, epsilon over 8k; one seed) scored -3.5 / 30%,
# below every 84x84 seed.  From the state vector: 1.4 / 58% in 20k steps.
# Reproduce: python train.py experiment=level3 (add torch_threads=1 agent.actor_learner=false to match).
defaults:
  - override /env: level3
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level3, env: level3}  # what the preset is for: env=<other> contradicts it
total_steps: 100000
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 40k steps, as the runs above
