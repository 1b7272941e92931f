# @package _global_
# small_cnn on gray 64x64 frame stacks of 4.
defaults:
  - override /model: small_cnn
  - override /preprocess: gray64_stack4
