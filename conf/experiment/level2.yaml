# @package _global_
# Level 2 from pixels: 3 orbs at once, faster, wall bounces.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, this 2-core CPU machine with
# three training runs sharing its two cores; docs/ladder.md, "DrQ's pairing to 100k steps"):
# 100,000 steps in 42-59 min -> game score 5.7 [1.8, 6.1] (median [min, max]), 68% [58%, 69%] of
# the good orbs caught; random -4.3, scripted expert 15.5.  NOT learned to the expert's level
# (0.37 of it; half the way from random to the expert).
# Twice the budget (total_steps=200000 agent.exploration_fraction=0.2, epsilon over the same 40k;
# 100-116 min a seed on one core): 8.7 [6.1, 9.0], 73% caught, 0.56 of the expert (3 seeds).
# DrQ's pairing (Kostrikov et al. 2021): each sampled frame shifted by up to 4 pixels
# (agent.augment=random_shift) and batches of 128.  The same preset with batches of 32 and no
# shifts scored 0.7 [-1.3, 0.8] (53% caught) at 100k in 25-31 min; every DrQ seed ended above
# every one of those.  Without the shifts, more replay (batches of 128, or an update every step)
# fell behind it: the shifts are what lets the pixel network use the extra updates.
# 84x84 frames: the one change of the 64x64 ablation outside the noise (64x64 scored -2.0 [-2.4, -1.5]).
# reward=sparse: shaping toward the lowest orb (reward=potential) slows the state-vector agent
# on this level (1.8 vs 8.5 at 40k).
# From the state vector, add agent.augment=null (shifts need frames) and agent.batch_size=32 to
# match docs/ladder.md's state-vector runs: env.kwargs.obs_type=state model=mlp preprocess=none ...
# Reproduce: python train.py experiment=level2 (add torch_threads=1 agent.actor_learner=false to match).
defaults:
  - override /env: level2
  - override /reward: sparse
  - override /preprocess: gray84_stack4

preset: {name: level2, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 100000
agent:
  exploration_fraction: 0.4   # epsilon 1 -> 0.02 over the first 40k steps, as the runs above
  batch_size: 128             # DrQ's pairing: 4x the samples per update ...
  augment: random_shift       # ... each frame shifted by up to agent.augment_pad=4 pixels (dqn/augment.py)
