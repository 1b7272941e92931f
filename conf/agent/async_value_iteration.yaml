# Asynchronous DP (lecture 000): single-state backups in random order or by largest Bellman error
family: tabular
name: async_value_iteration
gamma: 0.99
theta: 1.0e-06
order: prioritized    # random | prioritized
