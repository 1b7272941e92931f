# @package _global_
# Level 3 from pixels (DQN preset of the main job, conf/agent/dqn_pixels.yaml).
# MEASURED: (filled in from benchmarks/ladder.py)
defaults:
  - override /env: level3

total_steps: 150000
