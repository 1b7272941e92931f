# @package _global_
# Level 4 from pixels (DQN preset of the main job, conf/agent/dqn_pixels.yaml).
# MEASURED: (filled in from benchmarks/ladder.py)
defaults:
  - override /env: level4

preset: {name: level4, env: level4}  # what the preset is for: env=<other> contradicts it
total_steps: 150000
