# Backstep punishment (lecture 000): -w when the agent reverses its last move.
terms: {backstep: 0.05}
