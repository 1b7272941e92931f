# @package _global_
# Level 3 from pixels (DQN preset of the main job, conf/agent/dqn_pixels.yaml).
# MEASURED: (filled in from benchmarks/ladder.py)
defaults:
  - override /env: level3

preset: {name: level3, env: level3}  # what the preset is for: env=<other> contradicts it
total_steps: 80000
