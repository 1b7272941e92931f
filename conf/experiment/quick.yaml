# @package _global_
# A smoke run in well under a minute: tiny budget, small memory, no periodic checkpoints.
total_steps: 2000
agent:
  buffer_size: 2000
  learning_starts: 500
  target_update_interval: 200
eval:
  every_steps: 1000
  episodes: 2
checkpoint:
  every_steps: 1000
