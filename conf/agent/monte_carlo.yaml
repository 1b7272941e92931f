# First-visit Monte Carlo evaluation of the uniformly random policy (lecture 001 'Monte Carlo Sampling')
family: tabular
name: monte_carlo
gamma: 1.0
episodes: 1000
