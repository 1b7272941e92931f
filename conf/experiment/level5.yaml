# @package _global_
# Level 5 from pixels (DQN preset of the main job, conf/agent/dqn_pixels.yaml).
# MEASURED: (filled in from benchmarks/ladder.py)
defaults:
  - override /env: level5

preset: {name: level5, env: level5}  # what the preset is for: env=<other> contradicts it
total_steps: 50000
