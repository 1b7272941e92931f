# @package _global_
# CartPole-v1 from its state vector (any Gymnasium id works the same way: change env.id).
# Package _global_ so that it brings DQN defaults tuned for CartPole (those of the
# rl-baselines3-zoo: bulk updates, frequent target syncs); the command line still wins.
defaults:
  - override /agent: dqn
  - override /model: mlp
  - override /preprocess: none
  - override /reward: sparse

env:
  family: gym
  id: CartPole-v1
  max_episode_steps: null
  kwargs: {}
  threshold: 475  # steps_to_threshold: the first evaluation whose mean return reaches this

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
