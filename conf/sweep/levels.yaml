# @package _global_
# Question: how much harder is each goal level, and a wider arena, for the same DQN budget?
# Grid: levels 1-5 x 3 seeds (state vectors, MLP) = 15 runs of 40k env steps; add
# `env.kwargs.level.arena_scale=1.0,1.5,2.0` on the command line to sweep arena sizes too.
# Expected run time on a 2-core CPU: ~20 min, estimated from the reward-shaping sweep (not run in full yet).
#   python train.py -m +sweep=levels
defaults:
  - override /model: mlp
  - override /preprocess: none

env:
  kwargs:
    obs_type: state
preprocess:
  frame_skip: 2
total_steps: 40000
agent:
  learning_starts: 1000
  exploration_fraction: 0.2
  lr: 5.0e-4
  target_update_interval: 500
eval:
  every_steps: 5000
  video: false
checkpoint:
  every_steps: 0
progress: false

hydra:
  sweeper:
    params:
      env: level1,level2,level3,level4,level5
      seed: 0,1,2
