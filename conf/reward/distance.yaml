# Reward distance reduction (lecture 000): +w when the basket gets closer to the target orb.
terms: {distance: 0.05}
