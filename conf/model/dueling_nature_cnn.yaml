defaults:
  - nature_cnn
dueling: true
