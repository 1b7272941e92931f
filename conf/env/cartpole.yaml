# @package _global_
# CartPole-v1 from its state vector (any Gymnasium id works the same way: change env.id).
# Env settings only: what the env needs (an MLP, no image preprocessing, no OrbCatch shaping).
# Tuned agent settings are presets: experiment=cartpole_dqn (DQN, SB3 DQN), experiment=cartpole_nfq.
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
