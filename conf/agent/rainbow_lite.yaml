# DQN with the three options that matter most in practice: Double, 3-step returns, PER
# (with model=dueling_* this is four of Rainbow's six parts).
defaults:
  - dqn
name: rainbow_lite
double_dqn: true
n_step: 3
prioritized: true
