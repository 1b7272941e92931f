# @package _global_
# Question: which Q-network learns level 1 fastest per env step and per CPU second --
# nature_cnn, small_cnn, dueling small_cnn (pixels, gray 64x64 x 4), or an MLP on the state?
# Grid: 4 architectures x 3 seeds = 12 runs of 30k env steps.
# Expected run time on a 2-core CPU: ~1 h, estimated from the main job (163 steps/s for small_cnn,
# nature_cnn ~3x slower); not run in full yet.
#   python train.py -m +sweep=architectures
defaults:
  - override /env: level1

total_steps: 30000
agent:
  learning_starts: 2000
  exploration_fraction: 0.2
eval:
  every_steps: 5000
  video: false
checkpoint:
  every_steps: 0
progress: false

hydra:
  sweeper:
    params:
      +arch: nature_cnn,small_cnn,dueling_small_cnn,mlp_state
      seed: 0,1,2
