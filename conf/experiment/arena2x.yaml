# @package _global_
# A 2x arena (level 2's orbs, 800 wide, 5 orbs at once) from pixels.
defaults:
  - override /env: level2

env:
  kwargs:
    level:
      name: arena2x
      arena_scale: 2.0
      max_orbs: 5
preset: {name: arena2x, env: level2}  # what the preset is for: env=<other> contradicts it
total_steps: 40000
