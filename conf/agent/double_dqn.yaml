defaults:
  - dqn
name: double_dqn
double_dqn: true
