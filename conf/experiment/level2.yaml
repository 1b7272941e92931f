# @package _global_
# Level 2 from pixels (DQN preset of the main job, conf/agent/dqn_pixels.yaml).
# MEASURED: (filled in from benchmarks/ladder.py)
defaults:
  - override /env: level2

preset: {name: level2, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 80000
