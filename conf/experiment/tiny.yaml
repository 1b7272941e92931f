# @package _global_
# CartPole in seconds: the budget of the tests' sweeps (python train.py -m +sweep=tiny).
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
