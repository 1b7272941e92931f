# @package _global_
# NFQ (Riedmiller 2005) on CartPole-v1: a fit after every episode, MLP [64, 64].  Reached a greedy
# mean of 475 after a median 12.5k env steps (144 episodes) over 3 seeds, ~13 min a seed here
# (docs/benchmark.md).
#   python train.py experiment=cartpole_nfq
defaults:
  - override /env: cartpole
  - override /agent: nfq

preset:
  name: cartpole_nfq
  requires:
    agent.family: [nfq]
    env.id: [CartPole-v1]

agent:
  hidden_sizes: [64, 64]
total_steps: 50000
eval:
  every_steps: 2500
  episodes: 10
