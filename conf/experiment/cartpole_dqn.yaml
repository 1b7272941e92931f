# @package _global_
# DQN on CartPole-v1 with the rl-baselines3-zoo's tuned settings (bulk updates: 128 gradient
# steps every 256 env steps, frequent target syncs).  Also for agent=sb3_dqn (the same keys).
# Reaches a greedy mean of 475 in 22.5k-30k env steps (3 seeds), ~50 s a run on this 2-core CPU
# (docs/benchmark.md).
#   python train.py experiment=cartpole_dqn
defaults:
  - override /env: cartpole
  - override /agent: dqn

preset:
  name: cartpole_dqn
  requires:  # train.py refuses the preset with anything else (its keys would not mean the same)
    agent.family: [online, sb3]
    env.id: [CartPole-v1]

agent:
  lr: 2.3e-3
  batch_size: 64
  buffer_size: 100000
  learning_starts: 1000
  train_freq: 256
  gradient_steps: 128
  target_update_interval: 10
  exploration_fraction: 0.16
  final_epsilon: 0.04
  max_grad_norm: 10.0

model:
  hidden_sizes: [256, 256]

total_steps: 50000
eval:
  every_steps: 5000
  episodes: 10
