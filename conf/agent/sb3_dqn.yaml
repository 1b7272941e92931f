# stable-baselines3's DQN on our pipeline (orbcatch/baselines/sb3_dqn.py): the same keys as dqn.yaml,
# so `agent=sb3_dqn` takes the same overrides.  Settings SB3 lacks (double_dqn, prioritized,
# dueling, loss=mse) are logged as WARNING lines and not applied.
defaults:
  - dqn
name: sb3_dqn
family: sb3
