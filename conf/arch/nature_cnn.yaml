# @package _global_
# nature_cnn on gray 64x64 frame stacks of 4.
defaults:
  - override /model: nature_cnn
  - override /preprocess: gray64_stack4
