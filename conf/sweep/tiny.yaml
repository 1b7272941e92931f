# @package _global_
# A 2x2 grid in seconds, for the tests and for trying a launcher:
#   python train.py -m +sweep=tiny hydra/launcher=submitit_local
defaults:
  - override /env: cartpole

total_steps: 300
agent:
  learning_starts: 100
  buffer_size: 1000
  train_freq: 4
  gradient_steps: 1
eval:
  every_steps: 150
  episodes: 2
  video: false
checkpoint:
  every_steps: 0
progress: false
torch_threads: 1

hydra:
  sweeper:
    params:
      agent.lr: 1e-3,5e-4
      seed: 0,1
