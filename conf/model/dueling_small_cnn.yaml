defaults:
  - small_cnn
dueling: true
