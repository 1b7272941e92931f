# @package _global_
# CartPole-v1 from its state vector (any Gymnasium id works the same way: change env.id).
# Package _global_ so that it can bring DQN defaults tuned for CartPole (CleanRL's, with a
# shorter schedule); anything on the command line still wins.
defaults:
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
  lr: 2.5e-4
  buffer_size: 50000
  learning_starts: 1000
  batch_size: 128
  train_freq: 1
  gradient_steps: 1
  target_update_interval: 500
  exploration_fraction: 0.2
  final_epsilon: 0.05
  max_grad_norm: 10.0

total_steps: 50000
eval:
  every_steps: 5000
  episodes: 10
