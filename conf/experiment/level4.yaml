# @package _global_
# Level 4 from pixels: the good colour flips every 150 steps; the band at the top shows it.
# Measured (seeds 0, 1, 2, torch_threads=1, agent.actor_learner=false, one core each of this 2-core
# CPU machine beside another training run; docs/ladder.md): 100,000 steps in 36-47 min -> game
# score -2.7 [-3.6, -1.2] (median [min, max]), 43% [35%, 50%] of the good orbs caught; random
# -5.4, scripted expert 23.6.  NOT learned: above random, 0.06-0.14 of the way to the expert.
# But it reads the goal from the pixels: on 50 paired episodes (benchmarks/ladder_cue.py) it
# scores -2.48 / -1.94 / -1.88 with the band, and a band that always shows the wrong colour costs
# it 3.4-4.4 points an episode (Wilcoxon p < 1e-8), a hidden one 1.8-3.1.
# The auxiliary state loss (agent.aux_state_weight=1.0, orbcatch/dqn/aux_state.py): a linear head
# predicts the state vector, which on this level holds the goal, from the conv features; the
# agent still acts from pixels alone.  The preset before it (DrQ alone, agent.aux_state_weight=0,
# 34-45 min) scored -3.5 [-4.2, -2.8], and -3.26 to -3.84 on the paired episodes (every aux seed
# above every one of those); a wrong band cost it 0.5-1.6 points.  Trained without the band
# (env.kwargs.level.show_goal_cue=false, 3 seeds) the aux preset scores -4.50 / -4.34 / -3.96 on
# those episodes, 2.0-2.4 below the same seed seeing the band (DrQ alone's twin: -4.06 to -4.18):
# what the aux loss adds is read from the band.
# Level 3's recipe: 84x84 frames, reward=sparse, epsilon over the first 40k steps, DrQ's pairing
# (random shifts with batches of 128).  The preset before it (64x64, reward=potential, 150k steps,
# batches of 32, seed 0, 24 min): -4.3 / 29% caught, and it ignored the band (wrong band: -4.2);
# every DrQ seed ended above it.  From the state vector (seed 0): -0.4 / 50% in 20k steps, and a
# wrong goal entry drops it to -6.5 (env.kwargs.obs_type=state model=mlp preprocess=none
# preprocess.frame_skip=4 agent.augment=null agent.aux_state_weight=0 agent.batch_size=32
# agent.exploration_fraction=0.1 reward=potential total_steps=20000 agent.learning_starts=1000;
# the aux loss and the shifts need frames).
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
  aux_state_weight: 1.0       # the auxiliary state loss, lambda = 1 (dqn/aux_state.py): the goal is in the state
