# @package _global_
# stable-baselines3's DQN with the same tuned CartPole settings as experiment=cartpole_dqn.
defaults:
  - cartpole_dqn
  - override /agent: sb3_dqn

preset:
  name: cartpole_sb3_dqn
