# @package _global_
# CartPole DQN in seconds: the budget of the tests' sweeps (python train.py -m +sweep=tiny).
defaults:
  - cartpole_dqn   # the DQN preset at a tiny budget

preset:
  name: tiny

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
