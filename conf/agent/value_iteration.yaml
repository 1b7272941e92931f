# Value iteration (lecture 000 'Value Iteration'; lecture 002): V(s) <- max_a sum_s' P [R + gamma V(s')]
family: tabular
name: value_iteration
gamma: 0.99
theta: 1.0e-06
form: vectorised      # readable: the slide's in-place loops; vectorised: array sweeps (any size)
max_sweeps: 100000
