# @package _global_
# Level 4 from pixels: the good colour flips every 150 steps; the band at the top shows it.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, one core each of this 2-core
# CPU machine; docs/ladder.md): 100,000 steps in 34-45 min -> game score -3.5 [-4.2, -2.8] (median
# [min, max]), 38% [31%, 40%] of the good orbs caught; random -5.4, scripted expert 23.6.  NOT
# learned: above random, under 0.1 of the way to the expert.  But it reads the goal from the
# pixels: on 50 paired episodes a band that always shows the wrong colour costs seeds 0 and 2
# 1.6 and 1.2 points an episode (Wilcoxon p < 0.001), seed 1 0.5 (p = 0.13).
# The same preset trained without the band (show_goal_cue=false, 3 seeds) scores -4.06 to -4.18 on
# those episodes, below every band-seeing seed (-3.26 to -3.84).
# With the auxiliary state loss (agent.aux_state_weight=1.0, 1 seed, 47 min): final -2.7, -2.48 on
# those episodes, and a wrong band costs it 3.4 points an episode (p < 1e-4): it reads the band
# more strongly.  Not in the preset until more seeds and its no-band twin are run.
# Level 3's recipe: 84x84 frames, reward=sparse, epsilon over the first 40k steps, DrQ's pairing
# (random shifts with batches of 128).  The preset before it (64x64, reward=potential, 150k steps,
# batches of 32, seed 0, 24 min): -4.3 / 29% caught, and it ignored the band (wrong band: -4.2);
# every DrQ seed ended above it.  From the state vector (seed 0): -0.4 / 50% in 20k steps, and a
# wrong goal entry drops it to -6.5 (env.kwargs.obs_type=state model=mlp preprocess=none
# preprocess.frame_skip=4 agent.augment=null agent.batch_size=32 agent.exploration_fraction=0.1
# reward=potential total_steps=20000 agent.learning_starts=1000).
# Reproduce: python train.py experiment=level4 (add torch_threads=1 agent.actor_learner=false to match).
defaults:
  - override /env: level4
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level4, env: level4}  # what the preset is for: env=<other> contradicts it
total_steps: 100000
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 40k steps, as the runs above
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
