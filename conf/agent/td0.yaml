# TD(0) evaluation of the uniformly random policy (lecture 002): V(s) += alpha (r + gamma V(s') - V(s))
family: tabular
name: td0
gamma: 1.0
alpha: 0.05
alpha_schedule: constant   # constant | decaying
omega: 1.0
episodes: 1000
