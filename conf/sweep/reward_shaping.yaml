# @package _global_
# Question: which reward shaping helps DQN learn level 1 from its state vector -- measured by
# the unshaped game score and catch rate, never by the shaped return -- and does the
# potential-based one leave the learned policy's game score unharmed (Ng et al. 1999)?
# Grid: 5 rewards x 3 seeds = 15 runs of 25k env steps (MLP on the state vector, cheap).
# Run time on this 2-core CPU (joblib, 2 jobs at a time, 1 torch thread each): 8 min, measured.
#   python train.py -m +sweep=reward_shaping
#   python -m orbcatch.tools.sweep_report multirun/<date>/<time>
defaults:
  - override /env: level1
  - override /model: mlp
  - override /preprocess: none

env:
  kwargs:
    obs_type: state
preprocess:
  frame_skip: 2
total_steps: 25000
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
      reward: sparse,distance,backstep,potential,step_cost
      seed: 0,1,2
