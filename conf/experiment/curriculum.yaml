# @package _global_
# Levels 1 -> 5 with one DQN (state vectors, MLP): promoted when the greedy evaluation's catch
# rate reaches promote_at.  Logged as one run (charts/curriculum_level).
defaults:
  - override /env: level1
  - override /model: mlp
  - override /preprocess: none

curriculum:
  levels: [1, 2, 3, 4, 5]
  promote_at: 0.8

env:
  kwargs:
    obs_type: state
preprocess:
  frame_skip: 2
total_steps: 150000
agent:
  learning_starts: 1000
  exploration_fraction: 0.1
  lr: 5.0e-4
  target_update_interval: 500
eval:
  every_steps: 5000
