defaults:
  - mlp
dueling: true
