# @package _global_
# An MLP on OrbCatch's state vector (no pixels).
defaults:
  - override /model: mlp
  - override /preprocess: none
env:
  kwargs:
    obs_type: state
preprocess:
  frame_skip: 2
