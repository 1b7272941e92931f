# @package _global_
# dueling_small_cnn on gray 64x64 frame stacks of 4.
defaults:
  - override /model: dueling_small_cnn
  - override /preprocess: gray64_stack4
