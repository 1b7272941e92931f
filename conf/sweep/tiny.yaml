# @package _global_
# A 2x2 grid in seconds (4 CartPole jobs of 300 steps: 29 s on a 2-core CPU with both cores busy
# training), for the tests and for trying a launcher:
#   python train.py -m +sweep=tiny hydra/launcher=submitit_local
defaults:
  - override /experiment: tiny

hydra:
  sweeper:
    params:
      agent.lr: 1e-3,5e-4
      seed: 0,1
